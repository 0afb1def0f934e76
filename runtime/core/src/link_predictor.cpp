#include "gnnav/runtime/link_predictor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "gnnav/common/error.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/scoped_threads.h"

namespace gnnav::runtime {
namespace {

// Softmax over the candidates' support logits, in place. The logits are floats: the largest is
// subtracted in float, the rest in double, as the shares were always computed.
void softmax(std::vector<double>& x) {
  float top = -std::numeric_limits<float>::infinity();
  for (double v : x) top = std::max(top, static_cast<float>(v));
  double sum = 0;
  for (double& v : x) sum += v = std::exp(static_cast<double>(static_cast<float>(v) - top));
  for (double& v : x) v /= sum;
}

}  // namespace

LinkPredictor::LinkPredictor(const RuntimeModel& model)
    : model_(&model),
      tables_(model.category_tables()),
      encoder_(model.file(), tables_->projection),
      scoring_(model.file().params) {}

std::vector<Ranked> LinkPredictor::rank(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) {
  std::vector<Ranked> out;
  rank(scene, target, candidates, out);
  return out;
}

void LinkPredictor::keep_known(const SceneGraph& scene) {
  std::optional<models::ScopedThreads> one_thread;
  if (scene.size() < models::kParallelRows) one_thread.emplace(1);
  encoder_.keep(scene);
}

void LinkPredictor::rank(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates,
                         std::vector<Ranked>& out) {
  check_query(scene, target, candidates);
  // A robot's scene graph (about 100 nodes) is far too small for threads, and our own kernels
  // stay on one below models::kParallelRows, but Eigen forks its GEMM for any product over
  // 50,000 multiply-adds: with two threads a query took 29% longer than with one
  // (BM_ObserveThenNextArea, docs/benchmarks.md). The caller's setting comes back afterwards.
  std::optional<models::ScopedThreads> one_thread;
  if (scene.size() < models::kParallelRows) one_thread.emplace(1);
  read_.assign(static_cast<size_t>(scene.size()), 0);
  for (int c : candidates) read_[static_cast<size_t>(c)] = 1;
  encoder_.update(scene, read_);
  score_candidates(target, candidates);
  collect_ranking(out);
}

void LinkPredictor::check_query(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) const {
  const int32_t vocab = static_cast<int32_t>(model_->file().vocabulary.size());
  if (target < 0 || target >= vocab) throw Error("link predictor: the target is not a category of the model");
  for (int c : candidates)
    if (c < 0 || c >= scene.size())
      throw Error("link predictor: candidate " + std::to_string(c) + " is not in the scene");
}

void LinkPredictor::Scores::grow(size_t nodes) {
  if (version.size() >= nodes) return;
  const size_t n = nodes + nodes / 4;
  version.resize(n, 0);
  logit.resize(n);
  probability.resize(n);
}

void LinkPredictor::Scores::copy(size_t node, const Scores& from) {
  version[node] = from.version[node];
  logit[node] = from.logit[node];
  probability[node] = from.probability[node];
}

// The candidates that map to a node, and those of them whose scores are stale: another target,
// or an embedding computed again since.
void LinkPredictor::score_candidates(int32_t target, const std::vector<int>& candidates) {
  if (target != scored_target_) {
    latest_scores_.version.assign(latest_scores_.version.size(), 0);
    known_scores_.version.assign(known_scores_.version.size(), 0);
    support_.assign(model_->file().vocabulary.size(), std::numeric_limits<float>::quiet_NaN());
  }
  scored_target_ = target;
  scored_.clear();
  todo_.clear();
  for (int c : candidates) {
    const int node = encoder_.node(c);
    if (node < 0) continue;
    scored_.push_back(c);
    const auto i = static_cast<size_t>(node);
    const uint64_t v = encoder_.version(node);
    latest_scores_.grow(i + 1);
    if (latest_scores_.holds(i, v)) continue;
    if (known_scores_.holds(i, v)) {
      latest_scores_.copy(i, known_scores_);
      continue;
    }
    latest_scores_.version[i] = v;
    todo_.push_back(node);
  }
  if (!todo_.empty()) score_nodes(target);
  if (model_->file().params.config.has_support_head()) score_support(target);
}

// Rows of a scoring pass: row 0 the target's, row i + 1 that of the i-th item; zero padding.
template <class RowOf>
int LinkPredictor::fill_rows(ContextPool::Context& c, int32_t target, const std::vector<int>& items, RowOf&& row_of) {
  const int var = c.ctx.scratch(c.rows, tables_->alone.cols());
  models::Matrix<float>& m = c.ctx.mutable_value(var);
  m.row(0) = tables_->alone.row(target);
  const auto n = static_cast<Eigen::Index>(items.size());
  for (Eigen::Index i = 0; i < n; ++i) m.row(i + 1) = row_of(items[static_cast<size_t>(i)]);
  m.bottomRows(c.rows - n - 1).setZero();
  return var;
}

// The link logits of (target, node) for the nodes in todo_, in one pass.
void LinkPredictor::score_nodes(int32_t target) {
  const auto n = static_cast<Eigen::Index>(todo_.size());
  ContextPool::Context& c = scoring_.for_size(static_cast<int32_t>(n) + 1);
  const int h = fill_rows(c, target, todo_, [&](int node) { return encoder_.embedding(node); });
  pairs_.assign(static_cast<size_t>(c.rows), {0, 0});  // padding pairs score the target with itself
  for (Eigen::Index i = 0; i < n; ++i) pairs_[static_cast<size_t>(i)] = {0, static_cast<int32_t>(i + 1)};
  const int logits = models::score_pairs(c.ctx, model_->file().params.config, c.params, h, pairs_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int node = todo_[static_cast<size_t>(i)];
    const auto k = static_cast<size_t>(node);
    latest_scores_.logit[k] = c.ctx.value(logits)(i, 0);
    latest_scores_.probability[k] = model_->file().calibration.probability(latest_scores_.logit[k]);
    if (encoder_.known_version(node) == latest_scores_.version[k]) {
      known_scores_.grow(k + 1);
      known_scores_.copy(k, latest_scores_);
    }
  }
}

// The support logits of the candidates' categories not scored yet for this target, in one pass
// (models::score_support reads categories encoded alone).
void LinkPredictor::score_support(int32_t target) {
  categories_.clear();
  for (const int object : scored_) {
    const int32_t cat = encoder_.category(encoder_.node(object));
    if (!std::isnan(support_[static_cast<size_t>(cat)])) continue;
    support_[static_cast<size_t>(cat)] = 0;  // claimed: listed once
    categories_.push_back(cat);
  }
  if (categories_.empty()) return;
  const auto n = static_cast<Eigen::Index>(categories_.size());
  ContextPool::Context& c = scoring_.for_size(static_cast<int32_t>(n) + 1);
  const int a = fill_rows(c, target, categories_, [&](int32_t cat) { return tables_->alone.row(cat); });
  support_targets_.assign(static_cast<size_t>(c.rows), 0);
  support_candidates_.assign(static_cast<size_t>(c.rows), 0);
  for (Eigen::Index i = 0; i < n; ++i) support_candidates_[static_cast<size_t>(i)] = static_cast<int32_t>(i + 1);
  const int s =
      models::score_support(c.ctx, model_->file().params.config, c.params, a, a, support_targets_, support_candidates_);
  for (Eigen::Index i = 0; i < n; ++i)
    support_[static_cast<size_t>(categories_[static_cast<size_t>(i)])] = c.ctx.value(s)(i, 0);
}

// The query's (share, object) keys in the last ranking's order, the objects new to it after,
// then sorted by insertion: from query to query the candidates and their order barely change
// (a share is the category's, normalised over the candidates), so the keys come nearly sorted
// and the sort is one pass, where std::sort's comparisons of 50 keys were a tenth of a query.
// The order is total (ties go to the lower object id), so it is the one any sort gives.
void LinkPredictor::sort_ranking() {
  slot_.assign(read_.size(), -1);
  for (size_t i = 0; i < scored_.size(); ++i) slot_[static_cast<size_t>(scored_[i])] = static_cast<int>(i);
  placed_.assign(scored_.size(), 0);
  next_order_.clear();
  for (const RankKey& k : order_) {
    const int i = k.object < static_cast<int>(slot_.size()) ? slot_[static_cast<size_t>(k.object)] : -1;
    if (i < 0 || std::exchange(placed_[static_cast<size_t>(i)], 1)) continue;
    next_order_.push_back({shares_[static_cast<size_t>(i)], k.object});
  }
  for (size_t i = 0; i < scored_.size(); ++i)
    if (!placed_[i]) next_order_.push_back({shares_[i], scored_[i]});
  const auto before = [](const RankKey& a, const RankKey& b) {
    return a.share != b.share ? a.share > b.share : a.object < b.object;
  };
  for (size_t i = 1; i < next_order_.size(); ++i) {
    const RankKey k = next_order_[i];
    size_t j = i;
    for (; j > 0 && before(k, next_order_[j - 1]); --j) next_order_[j] = next_order_[j - 1];
    next_order_[j] = k;
  }
  order_.swap(next_order_);
}

void LinkPredictor::collect_ranking(std::vector<Ranked>& out) {
  // The order first, then the entries.
  const bool support = model_->file().params.config.has_support_head();
  shares_.clear();
  for (const int object : scored_) {
    const auto k = static_cast<size_t>(encoder_.node(object));
    shares_.push_back(support ? support_[static_cast<size_t>(encoder_.category(static_cast<int>(k)))]
                              : latest_scores_.probability[k]);
  }
  if (support) softmax(shares_);
  sort_ranking();
  out.resize(order_.size());
  for (size_t r = 0; r < order_.size(); ++r) {
    const int node = encoder_.node(order_[r].object);
    Ranked& e = out[r];
    e.object = order_[r].object;
    e.logit = latest_scores_.logit[static_cast<size_t>(node)];
    e.probability = latest_scores_.probability[static_cast<size_t>(node)];
    e.share = order_[r].share;
    e.because = encoder_.because(node);
    e.remembered.reset();
  }
}

}  // namespace gnnav::runtime
