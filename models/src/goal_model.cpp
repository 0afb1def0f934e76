#include "gnnav/models/goal_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <tuple>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/models/model_metadata.h"
#include "gnnav/models/safetensors.h"
#include "gnnav/models/scoped_threads.h"

namespace gnnav::models {

namespace {
// 2: the task head and the pointers (1: a classifier per slot); 3: an ensemble of such models.
constexpr const char* kGoalFormatVersion = "2";
constexpr const char* kGoalEnsembleFormatVersion = "3";
constexpr int kMaxWidth = 4096;
constexpr int kMaxMembers = 64;

std::string member_prefix(size_t k) { return k == 0 ? "" : "member" + std::to_string(k) + "."; }

void add_member_tensors(std::vector<TensorToWrite>& tensors, const GoalParameters& p, const std::string& prefix) {
  for (const TensorSpec& t : p.layout.tensors())
    tensors.push_back({prefix + t.name,
                       "F32",
                       {t.rows, t.cols},
                       std::string_view(reinterpret_cast<const char*>(p.values.data() + t.offset), t.size() * 4)});
}

// The member count a file declares: 1 for version 2, gnnav_goal_members for version 3.
size_t declared_members(const ModelMetadata& meta) {
  const std::string& version = meta.at("gnnav_format_version");
  if (version == kGoalFormatVersion) return 1;
  if (version != kGoalEnsembleFormatVersion)
    meta.fail("goal parser format version " + version + ", this gnnav reads versions " + kGoalFormatVersion + " and " +
              kGoalEnsembleFormatVersion + " (retrain it with `gnnav goal train`)");
  const std::string& n = meta.at("gnnav_goal_members");
  int k = 0;
  for (char c : n) k = (c >= '0' && c <= '9' && k <= kMaxMembers) ? 10 * k + (c - '0') : kMaxMembers + 1;
  if (n.empty() || k < 2 || k > kMaxMembers)
    meta.fail("gnnav_goal_members must be a whole number in 2.." + std::to_string(kMaxMembers) + ", not \"" + n + "\"");
  return static_cast<size_t>(k);
}
}  // namespace

const std::array<const char*, kGoalSlots>& goal_slot_names() {
  static const std::array<const char*, kGoalSlots> n = {"action", "object", "subject"};
  return n;
}

const std::array<const char*, kGoalTasks>& goal_task_names() {
  static const std::array<const char*, kGoalTasks> n = {"clean", "cook", "cut", "pick_and_place", "delivery"};
  return n;
}

void GoalModelConfig::validate() const {
  auto width = [](int v, const char* what) {
    if (v < 1 || v > kMaxWidth)
      throw Error(std::string("goal model config: ") + what + " must be in 1.." + std::to_string(kMaxWidth));
  };
  width(token_dim, "token_dim");
  width(hidden, "hidden");
  width(slot_features, "slot_features");
  width(key_dim, "key_dim");
}

std::string GoalModelConfig::to_json() const {
  JsonWriter j(0);
  j.begin_object()
      .field("token_dim", token_dim)
      .field("hidden", hidden)
      .field("slot_features", slot_features)
      .field("key_dim", key_dim);
  j.end_object();
  return j.str();
}

GoalModelConfig GoalModelConfig::from_json(std::string_view json, const std::string& name) {
  const JsonValue v = JsonValue::parse(json, name);
  if (!v.is(JsonValue::Type::kObject)) throw Error(name + ": expected a JSON object");
  GoalModelConfig c;
  auto integer = [&](const char* key, int& out) {
    const JsonValue* x = v.find(key);
    if (x == nullptr || !x->is(JsonValue::Type::kNumber) || x->number() != std::floor(x->number()) ||
        std::abs(x->number()) > 1e9)
      throw Error(name + ": byte " + std::to_string(x ? x->offset() : v.offset()) + ": expected an integer \"" + key +
                  "\"");
    out = static_cast<int>(x->number());
  };
  integer("token_dim", c.token_dim);
  integer("hidden", c.hidden);
  integer("slot_features", c.slot_features);
  integer("key_dim", c.key_dim);
  try {
    c.validate();
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  return c;
}

ParameterLayout goal_layout(const GoalModelConfig& c) {
  c.validate();
  ParameterLayout p;
  const int pooled = kGoalSlots * c.slot_features;
  p.add("ctx1.weight", 3 * c.token_dim, c.hidden);
  p.add("ctx1.bias", 1, c.hidden);
  p.add("ctx2.weight", 3 * c.hidden, c.hidden);
  p.add("ctx2.bias", 1, c.hidden);
  p.add("pool.lin", c.hidden, pooled);
  p.add("pool.att_src", kGoalSlots, c.slot_features);
  p.add("pool.att_dst", kGoalSlots, c.slot_features);
  p.add("task.weight", pooled, kGoalTasks);
  p.add("task.bias", 1, kGoalTasks);
  for (size_t k = 0; k < kGoalPointers; ++k) {
    const std::string slot = std::string("ptr.") + goal_slot_names()[k + 1];
    p.add(slot + ".key", c.hidden, c.key_dim);
    p.add(slot + ".query", pooled, c.key_dim);
    p.add(slot + ".word", c.hidden, 1);
  }
  return p;
}

std::vector<std::string> tokenize(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (std::isalnum(u) && u < 128) {
      cur.push_back(static_cast<char>(std::tolower(u)));
    } else if (!cur.empty()) {
      out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

GoalBatch GoalBatch::from_sentences(const std::vector<Matrix<float>>& sentences, int token_dim) {
  GoalBatch b;
  int32_t tokens = 0;
  for (const auto& s : sentences) tokens += static_cast<int32_t>(s.rows());
  const int32_t n = tokens + static_cast<int32_t>(sentences.size());
  b.x.setZero(n, token_dim);
  b.prev.resize(static_cast<size_t>(n));
  b.next.resize(static_cast<size_t>(n));
  b.sentence_of.resize(static_cast<size_t>(n));
  b.pointer_begin.push_back(0);
  std::vector<std::array<int32_t, 2>> edges;  // (dst = sentence row, src = token)
  int32_t row = 0;
  for (size_t s = 0; s < sentences.size(); ++s) {
    const int32_t own = tokens + static_cast<int32_t>(s), len = static_cast<int32_t>(sentences[s].rows());
    b.sentence_rows.push_back(own);
    if (len > 0) b.x.middleRows(row, len) = sentences[s];
    for (int32_t i = 0; i < len; ++i) {
      b.prev[static_cast<size_t>(row + i)] = i > 0 ? row + i - 1 : own;
      b.next[static_cast<size_t>(row + i)] = i + 1 < len ? row + i + 1 : own;
      b.sentence_of[static_cast<size_t>(row + i)] = own;
      b.pointer_rows.push_back(row + i);
      edges.push_back({own, row + i});
    }
    b.prev[static_cast<size_t>(own)] = b.next[static_cast<size_t>(own)] = b.sentence_of[static_cast<size_t>(own)] = own;
    b.pointer_rows.push_back(own);
    b.pointer_begin.push_back(static_cast<int32_t>(b.pointer_rows.size()));
    if (len == 0) edges.push_back({own, own});  // an empty sentence attends to itself
    row += len;
  }
  b.graph.assign(n, edges);
  return b;
}

std::string serialize_goal_model(const GoalModelFile& m) {
  std::vector<TensorToWrite> tensors;
  add_member_tensors(tensors, m.params, "");
  tensors.push_back({"token_vectors",
                     "F32",
                     {m.token_vectors.rows(), m.token_vectors.cols()},
                     std::string_view(reinterpret_cast<const char*>(m.token_vectors.data()),
                                      static_cast<size_t>(m.token_vectors.size()) * 4)});
  for (size_t k = 0; k < m.ensemble.size(); ++k) {
    if (m.ensemble[k].values.size() != m.params.values.size())
      throw Error("goal parser: ensemble member " + std::to_string(k + 1) + " has another layout than member 0");
    add_member_tensors(tensors, m.ensemble[k], member_prefix(k + 1));
  }
  uint64_t h = 0xcbf29ce484222325ull;
  for (const auto& t : tensors) h = fnv1a64(t.data, h);
  std::map<std::string, std::string> meta = m.metadata;
  meta["gnnav_kind"] = "goal_parser";
  meta["gnnav_format_version"] = m.ensemble.empty() ? kGoalFormatVersion : kGoalEnsembleFormatVersion;
  if (!m.ensemble.empty()) meta["gnnav_goal_members"] = std::to_string(m.ensemble.size() + 1);
  meta["gnnav_goal_config"] = m.params.config.to_json();
  meta["gnnav_tokens"] = string_array_json(m.tokens);
  meta["gnnav_goal_vocabulary"] = m.vocabulary.to_json();
  meta["gnnav_checksum"] = hex64(h);
  return serialize_safetensors(tensors, meta);
}

GoalModelFile parse_goal_model(std::string_view bytes, const std::string& name) {
  const SafetensorsFile f = parse_safetensors(bytes, name);
  const ModelMetadata meta(f.metadata, name, "gnnav goal parser");
  meta.require_kind("goal_parser", "goal parser");
  const size_t members = declared_members(meta);
  GoalModelFile m(GoalModelConfig::from_json(meta.at("gnnav_goal_config"), name + " (gnnav_goal_config)"));
  m.tokens = meta.strings("gnnav_tokens");
  if (!std::is_sorted(m.tokens.begin(), m.tokens.end())) meta.fail("gnnav_tokens must be sorted");
  m.vocabulary = GoalVocabulary::from_json(meta.at("gnnav_goal_vocabulary"), name + " (gnnav_goal_vocabulary)");
  uint64_t h = 0xcbf29ce484222325ull;
  auto take = [&](const std::string& tensor, int64_t rows, int64_t cols, float* out) {
    read_f32_tensor(f, name, tensor, rows, cols, out, h);
  };
  auto take_member = [&](GoalParameters& p, const std::string& prefix) {
    for (const TensorSpec& t : p.layout.tensors()) take(prefix + t.name, t.rows, t.cols, p.values.data() + t.offset);
  };
  take_member(m.params, "");
  m.token_vectors.resize(static_cast<Eigen::Index>(m.tokens.size()), m.params.config.token_dim);
  take("token_vectors", static_cast<int64_t>(m.tokens.size()), m.params.config.token_dim, m.token_vectors.data());
  // Counted before the members are allocated: each tensor read must then be in the file.
  if (f.tensors.size() != members * m.params.layout.tensors().size() + 1)
    meta.fail(f.tensors.size() > members * m.params.layout.tensors().size() + 1
                  ? "unexpected extra tensors in the file"
                  : "the file holds fewer tensors than its " + std::to_string(members) + " members need");
  m.ensemble.assign(members - 1, GoalParameters(m.params.config));
  for (size_t k = 1; k < members; ++k) take_member(m.ensemble[k - 1], member_prefix(k));
  meta.require_checksum(h);
  // The keys serialize_goal_model writes are dropped (it writes them again); the trainer's own
  // (gnnav_goal_tasks, gnnav_goal_test_accuracy) stay, so `gnnav goal` can tell what it learned from.
  m.metadata = meta.extras({"gnnav_kind", "gnnav_format_version", "gnnav_goal_config", "gnnav_tokens",
                            "gnnav_goal_vocabulary", "gnnav_checksum", "gnnav_goal_members"});
  return m;
}

namespace {

// The softmax of n contiguous scores, added into sum.
void add_softmax(std::vector<double>& sum, const float* scores, size_t n) {
  const float mx = *std::max_element(scores, scores + n);
  double total = 0;
  for (size_t i = 0; i < n; ++i) total += std::exp(static_cast<double>(scores[i] - mx));
  for (size_t i = 0; i < n; ++i) sum[i] += std::exp(static_cast<double>(scores[i] - mx)) / total;
}

// The likeliest entry of an averaged distribution and its probability (the first on a tie).
std::pair<int, double> likeliest(const std::vector<double>& sum, size_t members) {
  const auto best = std::max_element(sum.begin(), sum.end());
  return {static_cast<int>(best - sum.begin()), *best / static_cast<double>(members)};
}

}  // namespace

GoalPredictor::GoalPredictor(const GoalModelFile& m) : token_dim_(m.params.config.token_dim) {
  members_.push_back(bind_goal_parameters(ctx_, m.params));
  for (const auto& p : m.ensemble) members_.push_back(bind_goal_parameters(ctx_, p));
  mark_ = ctx_.mark();
}

GoalPrediction GoalPredictor::predict(const Matrix<float>& words) {
  // One sentence's products are far too small for threads, but Eigen forks its GEMM for any
  // product over 50,000 multiply-adds: the fork, the join and the spin-wait made a parse 2.4
  // times as slow with two threads as with one (BM_GoalParse, docs/instructions.md).
  const ScopedThreads one_thread(1);
  const auto batch = GoalBatch::from_sentences({words}, token_dim_);
  const auto n = static_cast<size_t>(words.rows());
  std::vector<double> task(kGoalTasks, 0.0);
  std::array<std::vector<double>, kGoalPointers> pointer;
  for (auto& p : pointer) p.assign(n + 1, 0.0);
  for (const auto& member : members_) {
    ctx_.rewind(mark_);
    const auto out = goal_forward(ctx_, member, ctx_.constant(batch.x), batch);
    add_softmax(task, ctx_.value(out.task).data(), kGoalTasks);  // [1, 5], and each pointer [n + 1, 1]
    for (size_t k = 0; k < kGoalPointers; ++k) add_softmax(pointer[k], ctx_.value(out.pointers[k]).data(), n + 1);
  }
  GoalPrediction g;
  std::tie(g.task, g.probability[0]) = likeliest(task, members_.size());
  std::tie(g.object_word, g.probability[1]) = likeliest(pointer[0], members_.size());
  std::tie(g.subject_word, g.probability[2]) = likeliest(pointer[1], members_.size());
  for (int* word : {&g.object_word, &g.subject_word})
    if (*word == static_cast<int>(n)) *word = -1;
  return g;
}

}  // namespace gnnav::models
