#include "gnnav/train/goal_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/progress.h"
#include "gnnav/common/random.h"
#include "gnnav/models/json_value.h"
#include "gnnav/train/adam.h"
#include "gnnav/train/tape.h"

extern const unsigned char gnnav_cut_templates[];
extern const std::size_t gnnav_cut_templates_size;

namespace gnnav::train {

std::string_view builtin_cut_templates() { return {reinterpret_cast<const char*>(gnnav_cut_templates), gnnav_cut_templates_size}; }

namespace {

using models::JsonValue;

// AI2-THOR object types by kind, as the detector names them. The label is the lower-cased
// type, the text the words ("ButterKnife" -> "butter knife").
const std::vector<std::string> kPickupable = {"Apple", "Book", "Bottle", "Bowl", "Bread", "ButterKnife", "Candle", "CellPhone", "Cloth",
                                              "CreditCard", "Cup", "DishSponge", "Egg", "Fork", "Kettle", "KeyChain", "Knife", "Ladle",
                                              "Lettuce", "Mug", "Pan", "PaperTowelRoll", "Pen", "Pencil", "PepperShaker", "Plate", "Pot",
                                              "Potato", "RemoteControl", "SaltShaker", "SoapBar", "SoapBottle", "Spatula", "Spoon",
                                              "SprayBottle", "Statue", "Tomato", "Towel", "Vase", "Watch", "WineBottle"};
const std::vector<std::string> kReceptacle = {"Bowl", "Box", "Cabinet", "CoffeeMachine", "CounterTop", "Cup", "DiningTable", "Drawer",
                                              "Fridge", "GarbageCan", "Microwave", "Mug", "Pan", "Plate", "Pot", "Shelf", "SideTable",
                                              "Sink", "Sofa", "Toaster"};
const std::vector<std::string> kCookable = {"Bread", "Egg", "Lettuce", "Potato", "Tomato", "Apple"};
const std::vector<std::string> kCleanable = {"Bowl", "ButterKnife", "Cup", "Fork", "Knife", "Ladle", "Mug", "Pan", "Plate", "Pot",
                                             "Spatula", "Spoon"};
const std::vector<std::string> kSliceable = {"Apple", "Bread", "Lettuce", "Potato", "Tomato"};

std::string label_of(const std::string& type) {
  std::string s;
  for (char c : type) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return s;
}
std::string text_of(const std::string& type) {
  std::string s;
  for (size_t i = 0; i < type.size(); ++i) {
    const char c = type[i];
    if (i > 0 && std::isupper(static_cast<unsigned char>(c))) s.push_back(' ');
    s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return s;
}

std::string replace_word(std::string s, const std::string& slot, const std::string& with) {
  // Replaces the slot as a whole word ("obj1" but not inside "obj12").
  for (size_t at = s.find(slot); at != std::string::npos; at = s.find(slot, at + with.size())) {
    const bool left = at == 0 || !std::isalnum(static_cast<unsigned char>(s[at - 1]));
    const bool right = at + slot.size() >= s.size() || !std::isalnum(static_cast<unsigned char>(s[at + slot.size()]));
    if (left && right) s.replace(at, slot.size(), with);
    else at += 1;
  }
  return s;
}

struct Group {
  std::string task, variant, key;  // key: the group name within the task, e.g. "complete/Microwave"
  std::vector<std::string> templates;
};

std::vector<Group> read_groups(std::string_view text, const std::string& name) {
  const JsonValue doc = JsonValue::parse(text, name);
  if (!doc.is(JsonValue::Type::kObject)) throw Error(name + ": byte 0: expected an object of tasks");
  std::vector<Group> out;
  for (const auto& [task, variants] : doc.object()) {
    if (!variants.is(JsonValue::Type::kObject))
      throw Error(name + ": byte " + std::to_string(variants.offset()) + ": expected an object of template lists for task " + task);
    for (const auto& [key, list] : variants.object()) {
      if (!list.is(JsonValue::Type::kArray))
        throw Error(name + ": byte " + std::to_string(list.offset()) + ": expected an array of templates for " + task + "/" + key);
      Group g{task, key.substr(0, key.find('/')), key, {}};
      for (const auto& t : list.array()) {
        if (!t.is(JsonValue::Type::kString)) throw Error(name + ": byte " + std::to_string(t.offset()) + ": expected a template string");
        g.templates.push_back(t.string());
      }
      out.push_back(std::move(g));
    }
  }
  return out;
}

bool mentions(const std::string& text, const std::string& word) {
  const auto toks = models::tokenize(text);
  return std::find(toks.begin(), toks.end(), word) != toks.end();
}

// Every filling of one template: the sentences and their goals.
std::vector<GoalExample> fill(const Group& g, const std::string& tmpl) {
  std::vector<GoalExample> out;
  const std::string group = g.task + "/" + g.key;
  auto example = [&](std::string text, std::string action, std::string object, std::string subject) {
    out.push_back({std::move(text), {std::move(action), std::move(object), std::move(subject)}, group});
  };
  const bool has1 = tmpl.find("obj1") != std::string::npos, has2 = tmpl.find("obj2") != std::string::npos;
  const bool has = replace_word(tmpl, "obj", "#") != tmpl;
  if (g.task == "picknplace") {
    for (const auto& a : kPickupable)
      for (const auto& b : kReceptacle)
        if (a != b) example(replace_word(replace_word(tmpl, "obj1", text_of(a)), "obj2", text_of(b)), "contain", label_of(a), label_of(b));
  } else if (g.task == "object_delivery") {
    const std::string implied = g.key.rfind("implicit/", 0) == 0 ? g.key.substr(9) : "";
    if (has) {
      for (const auto& a : implied.empty() ? kPickupable : std::vector<std::string>{implied})
        example(replace_word(tmpl, "obj", text_of(a)), "contain", label_of(a), "hand");
    } else {
      example(tmpl, "contain", "unknown", "hand");
    }
  } else if (g.task == "cook") {
    const std::string appliance = g.key.substr(g.key.find('/') + 1);
    const bool named = appliance == "Microwave" ? mentions(tmpl, "microwave")
                       : appliance == "Toaster" ? mentions(tmpl, "toaster") || mentions(tmpl, "toast")
                                                : mentions(tmpl, "stove") || mentions(tmpl, "burner");
    const std::string subject = named ? label_of(appliance) : "unknown";
    if (has2)
      for (const auto& a : kCookable) example(replace_word(tmpl, "obj2", text_of(a)), "cook", label_of(a), subject);
    else
      example(tmpl, "cook", "unknown", subject);
  } else if (g.task == "clean") {
    if (has2)
      for (const auto& a : kCleanable) example(replace_word(tmpl, "obj2", text_of(a)), "clean", label_of(a), "sink");
    else
      example(tmpl, "clean", "unknown", "sink");
  } else if (g.task == "cut") {
    if (has1)
      for (const auto& a : kSliceable) example(replace_word(tmpl, "obj1", text_of(a)), "cut", label_of(a), "knife");
    else
      example(tmpl, "cut", "unknown", "knife");
  } else {
    throw Error("goal data: unknown task \"" + g.task + "\" in the templates");
  }
  return out;
}

}  // namespace

GoalDataset make_goal_dataset(const std::filesystem::path& sgl, const std::filesystem::path& cut, const GoalDataOptions& o) {
  // Without the SGL templates, the cut templates alone (the embedded default's parser).
  std::vector<Group> groups = sgl.empty() ? std::vector<Group>{} : read_groups(read_whole_file(sgl), sgl.string());
  const std::vector<Group> cuts = cut.empty() ? read_groups(builtin_cut_templates(), "cut_templates.json (built in)")
                                              : read_groups(read_whole_file(cut), cut.string());
  groups.insert(groups.end(), cuts.begin(), cuts.end());
  GoalDataset d;
  Rng rng(o.seed);
  std::array<std::set<std::string>, models::kGoalSlots> classes;
  for (const auto& g : groups) {
    std::set<std::string> seen;  // identical templates (some lists repeat one) count once
    int index = 0;
    for (const auto& t : g.templates) {
      if (!seen.insert(t).second) continue;
      ++d.templates;
      const bool held_out = o.hold_out_every > 0 && index++ % o.hold_out_every == o.hold_out_every - 1;
      d.held_out_templates += held_out;
      std::vector<GoalExample> all = fill(g, t);
      rng.shuffle(all);
      const size_t take = static_cast<size_t>(held_out ? o.test_fillings_per_template : o.fillings_per_template);
      if (all.size() > take) all.resize(take);
      for (auto& e : all) {
        for (size_t k = 0; k < models::kGoalSlots; ++k) classes[k].insert(e.goal[k]);
        (held_out ? d.test : d.train).push_back(std::move(e));
      }
    }
  }
  // Every class the model may answer, also those only the test set uses.
  for (const auto& list : {kPickupable, kReceptacle})
    for (const auto& t : list) classes[1].insert(label_of(t)), classes[2].insert(label_of(t));
  for (const char* s : {"unknown", "hand", "microwave", "toaster", "stoveburner", "sink", "knife"}) classes[1].insert(s), classes[2].insert(s);
  for (size_t k = 0; k < models::kGoalSlots; ++k) d.classes[k].assign(classes[k].begin(), classes[k].end());
  return d;
}

namespace {

models::Matrix<float> vectors_of(const std::vector<std::string>& tokens, const std::map<std::string, int>& index,
                                 const models::Matrix<float>& table) {
  models::Matrix<float> m = models::Matrix<float>::Zero(static_cast<Eigen::Index>(tokens.size()), table.cols());
  for (size_t i = 0; i < tokens.size(); ++i)
    if (auto it = index.find(tokens[i]); it != index.end()) m.row(static_cast<Eigen::Index>(i)) = table.row(it->second);
  return m;
}

}  // namespace

GoalTrainResult train_goal_parser(const GoalDataset& data, const models::WordVectors& vectors, const GoalTrainOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (data.train.empty()) throw Error("goal parser: no training sentences");
  models::GoalModelConfig config;
  config.token_dim = vectors.dim();
  config.classes = data.classes;
  GoalTrainResult r{models::GoalModelFile(config), {}, {}, 0, 0};
  models::GoalModelFile& m = r.model;
  // The token table: training words and class-name words, with their GloVe rows.
  std::set<std::string> words;
  for (const auto& e : data.train)
    for (auto& t : models::tokenize(e.text)) words.insert(t);
  for (const auto& list : data.classes)
    for (const auto& c : list)
      for (auto& t : models::tokenize(c)) words.insert(t);
  std::map<std::string, int> index;
  m.tokens.assign(words.begin(), words.end());
  m.token_vectors = models::Matrix<float>::Zero(static_cast<Eigen::Index>(m.tokens.size()), vectors.dim());
  for (size_t i = 0; i < m.tokens.size(); ++i) {
    index[m.tokens[i]] = static_cast<int>(i);
    if (const float* v = vectors.find(m.tokens[i])) m.token_vectors.row(static_cast<Eigen::Index>(i)) = models::ConstMatrixMap<float>(v, 1, vectors.dim());
  }
  // Xavier-style initialisation.
  Rng rng(o.seed);
  for (const auto& t : m.params.layout.tensors()) {
    auto w = m.params.tensor(t.name);
    const double scale = t.rows > 1 ? std::sqrt(6.0 / (t.rows + t.cols)) : 0.0;
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = static_cast<float>(scale * (2 * rng.uniform_double() - 1));
  }
  auto class_index = [&](size_t k, const std::string& c) {
    const auto& v = data.classes[k];
    return static_cast<int32_t>(std::lower_bound(v.begin(), v.end(), c) - v.begin());
  };
  std::vector<std::vector<std::string>> train_tokens;
  for (const auto& e : data.train) train_tokens.push_back(models::tokenize(e.text));

  Adam adam(m.params.values.size(), AdamOptions{o.lr, 0.9, 0.999, 1e-8, 0.0});
  Tape<float> tape(true, o.seed);
  std::vector<float> grads(m.params.values.size());
  std::vector<size_t> order(data.train.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  size_t cursor = order.size();
  ProgressBar bar("goal parser", static_cast<uint64_t>(o.steps), ProgressBar::Unit::kItems, "steps");
  if (!o.progress) bar.set_enabled(false);
  double loss_avg = 0;
  for (int step = 0; step < o.steps; ++step) {
    std::vector<models::Matrix<float>> sentences;
    std::array<std::vector<int32_t>, models::kGoalSlots> y;
    for (int b = 0; b < o.batch; ++b) {
      if (cursor >= order.size()) rng.shuffle(order), cursor = 0;
      const size_t i = order[cursor++];
      sentences.push_back(vectors_of(train_tokens[i], index, m.token_vectors));
      for (size_t k = 0; k < models::kGoalSlots; ++k) y[k].push_back(class_index(k, data.train[i].goal[k]));
    }
    const models::GoalBatch batch = models::GoalBatch::from_sentences(sentences, config.token_dim);
    tape.reset(o.seed + static_cast<uint64_t>(step));
    const auto pv = models::bind_goal_parameters(tape, m.params);
    const auto logits = models::goal_logits(tape, pv, tape.constant_from(batch.x), batch);
    std::array<Tape<float>::Var, models::kGoalSlots> losses;
    for (size_t k = 0; k < models::kGoalSlots; ++k) losses[k] = tape.softmax_cross_entropy(logits[k], y[k]);
    const auto loss = tape.row_sum(tape.concat_columns(tape.concat_columns(losses[0], losses[1]), losses[2]));
    loss_avg = step == 0 ? tape.value(loss)(0, 0) : 0.98 * loss_avg + 0.02 * tape.value(loss)(0, 0);
    tape.backward(loss);
    for (const auto& spec : m.params.layout.tensors()) {
      const auto& g = tape.grad(tape.parameters().at(spec.name));
      std::copy(g.data(), g.data() + g.size(), grads.begin() + static_cast<std::ptrdiff_t>(spec.offset));
    }
    adam.step(m.params.values, grads);
    bar.update(static_cast<uint64_t>(step + 1));
  }
  bar.finish();
  r.final_loss = loss_avg;

  auto accuracy = [&](const std::vector<GoalExample>& set) {
    SlotAccuracy a;
    a.examples = static_cast<int>(set.size());
    for (size_t start = 0; start < set.size(); start += 256) {
      std::vector<models::Matrix<float>> sentences;
      const size_t end = std::min(set.size(), start + 256);
      for (size_t i = start; i < end; ++i) sentences.push_back(vectors_of(models::tokenize(set[i].text), index, m.token_vectors));
      const auto batch = models::GoalBatch::from_sentences(sentences, config.token_dim);
      models::PlainContext<float> ctx;
      const auto pv = models::bind_goal_parameters(ctx, m.params);
      const auto logits = models::goal_logits(ctx, pv, ctx.constant(batch.x), batch);
      for (size_t i = start; i < end; ++i) {
        bool all = true;
        for (size_t k = 0; k < models::kGoalSlots; ++k) {
          Eigen::Index best = 0;
          ctx.value(logits[k]).row(static_cast<Eigen::Index>(i - start)).maxCoeff(&best);
          const bool ok = data.classes[k][static_cast<size_t>(best)] == set[i].goal[k];
          a.slot[k] += ok;
          all = all && ok;
        }
        a.goal += all;
      }
    }
    for (double& s : a.slot) s /= std::max(1, a.examples);
    a.goal /= std::max(1, a.examples);
    return a;
  };
  r.train = accuracy(data.train);
  r.test = accuracy(data.test);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gnnav::train
