#include "gnnav/train/goal_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "gnnav/common/error.h"
#include "gnnav/common/progress.h"
#include "gnnav/common/random.h"
#include "gnnav/models/scoped_threads.h"
#include "gnnav/train/adam.h"
#include "gnnav/train/fixed_gemm_blocking.h"
#include "gnnav/train/parameter_init.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {

namespace {

// The token table: the training words GloVe has, and every type's and lexicon word's words.
void build_token_table(models::GoalModelFile& m, const GoalDataset& data, const models::WordVectors& vectors) {
  std::set<std::string> words;
  for (const auto& e : data.train)
    for (auto& t : models::tokenize(e.text))
      if (vectors.find(t)) words.insert(t);
  for (const auto& [label, text] : data.vocabulary.types)
    for (auto& t : models::tokenize(text)) words.insert(t);
  for (const auto& [word, label] : data.vocabulary.lexicon) words.insert(word);
  m.tokens.assign(words.begin(), words.end());
  m.token_vectors = models::Matrix<float>::Zero(static_cast<Eigen::Index>(m.tokens.size()), vectors.dim());
  for (size_t i = 0; i < m.tokens.size(); ++i)
    if (const float* v = vectors.find(m.tokens[i]))
      m.token_vectors.row(static_cast<Eigen::Index>(i)) = models::ConstMatrixMap<float>(v, 1, vectors.dim());
}

// A sentence's tokens as the parser reads them (a word outside the table becomes the table word
// one typing error away, as in the runtime) and their rows.
struct Sentence {
  std::vector<std::string> tokens;
  models::Matrix<float> x;
};

Sentence read_sentence(const std::string& text, const models::GoalModelFile& m,
                       const std::map<std::string, int>& index) {
  Sentence s{models::tokenize(text), {}};
  s.x = models::Matrix<float>::Zero(static_cast<Eigen::Index>(s.tokens.size()), m.token_vectors.cols());
  for (size_t i = 0; i < s.tokens.size(); ++i) {
    auto it = index.find(s.tokens[i]);
    if (it == index.end())
      if (std::string near = models::one_edit_neighbour(s.tokens[i], m.tokens); !near.empty())
        s.tokens[i] = near, it = index.find(near);
    if (it != index.end()) s.x.row(static_cast<Eigen::Index>(i)) = m.token_vectors.row(it->second);
  }
  return s;
}

// Xavier-style weights; biases and other single-row tensors zero (their draws are still taken,
// which keeps the later tensors' values what they have always been for a seed).
void initialise_goal_parameters(models::GoalParameters& p, uint64_t seed) {
  Rng rng(seed);
  initialise_uniform(p.layout, p.values, rng, [](const models::TensorSpec& t) -> std::optional<double> {
    return t.rows > 1 ? glorot_bound(t) : 0.0;
  });
}

// One pointer's targets over a batch: per sentence, its words then its own row; the named
// words share the mass, or the own row takes it all.
models::ListwiseTargets pointer_targets(const models::GoalBatch& b, const std::vector<const std::vector<int>*>& words) {
  models::ListwiseTargets t;
  t.begin = b.pointer_begin;
  t.q.assign(b.pointer_rows.size(), 0.0f);
  for (size_t s = 0; s < words.size(); ++s) {
    const int32_t begin = b.pointer_begin[s], own = b.pointer_begin[s + 1] - 1;
    if (words[s]->empty()) t.q[static_cast<size_t>(own)] = 1.0f;
    for (int w : *words[s]) t.q[static_cast<size_t>(begin + w)] = 1.0f / static_cast<float>(words[s]->size());
    t.weight.push_back(1.0f);
  }
  return t;
}

// The decoded goals of a set, against their labels.
SlotAccuracy accuracy(const std::vector<GoalExample>& set, const models::GoalModelFile& m,
                      const std::map<std::string, int>& index) {
  SlotAccuracy a;
  a.examples = static_cast<int>(set.size());
  models::GoalPredictor predictor(m);
  for (const auto& e : set) {
    const Sentence s = read_sentence(e.text, m, index);
    const models::GoalPrediction p = predictor.predict(s.x);
    auto named = [&](size_t i) { return m.vocabulary.type_at(s.tokens, i); };
    const auto goal = models::decode_goal(m.vocabulary, p.task, p.object_word, p.subject_word, s.tokens.size(), named);
    bool all = true;
    for (size_t k = 0; k < models::kGoalSlots; ++k) {
      a.slot[k] += goal[k] == e.goal[k];
      all = all && goal[k] == e.goal[k];
    }
    a.goal += all;
  }
  for (double& s : a.slot) s /= std::max(1, a.examples);
  a.goal /= std::max(1, a.examples);
  return a;
}

// A batch of training sentences: their rows, tasks, and the words that name each pointer's slot.
struct GoalTrainingBatch {
  std::vector<models::Matrix<float>> xs;
  std::vector<int32_t> tasks;
  std::vector<const std::vector<int>*> objects, subjects;
};

// The training sentences in order, reshuffled at the start of every pass over them.
class GoalBatchSampler {
 public:
  GoalBatchSampler(size_t sentences, uint64_t seed) : order_(sentences), cursor_(sentences), rng_(seed) {
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  }
  GoalTrainingBatch next(const GoalDataset& data, const std::vector<Sentence>& sentences, int size) {
    GoalTrainingBatch b;
    for (int k = 0; k < size; ++k) {
      if (cursor_ >= order_.size()) rng_.shuffle(order_), cursor_ = 0;
      const size_t i = order_[cursor_++];
      b.xs.push_back(sentences[i].x);
      b.tasks.push_back(data.train[i].task);
      b.objects.push_back(&data.train[i].object_words);
      b.subjects.push_back(&data.train[i].subject_words);
    }
    return b;
  }

 private:
  std::vector<size_t> order_;
  size_t cursor_;
  Rng rng_;
};

// The optimiser's side of training: Adam, the tape (its memory reused step after step) and the
// flat gradient buffer.
struct GoalOptimiser {
  GoalOptimiser(const GoalTrainOptions& o, size_t parameters)
      : options{o.lr, 0.9, 0.999, 1e-8, 0.0}, adam(parameters), tape(true, o.seed), grads(parameters) {}
  AdamOptions options;
  AdamState adam;
  Tape<float> tape;
  std::vector<float> grads;
};

// One Adam step on a batch; returns the batch's loss before it.
double goal_train_step(GoalOptimiser& opt, models::GoalParameters& params, const GoalTrainingBatch& b,
                       uint64_t tape_seed) {
  const models::GoalBatch batch = models::GoalBatch::from_sentences(b.xs, params.config.token_dim);
  const auto object_targets = pointer_targets(batch, b.objects), subject_targets = pointer_targets(batch, b.subjects);
  Tape<float>& tape = opt.tape;
  tape.reset(tape_seed);
  const auto pv = models::bind_goal_parameters(tape, params);
  const auto out = models::goal_forward(tape, pv, tape.constant_from(batch.x), batch);
  const auto loss = tape.add(tape.softmax_cross_entropy(out.task, b.tasks),
                             tape.add(tape.listwise_cross_entropy(out.pointers[0], object_targets),
                                      tape.listwise_cross_entropy(out.pointers[1], subject_targets)));
  const double value = tape.value(loss)(0, 0);
  tape.backward(loss);
  tape.gradients_into(params.layout, opt.grads);
  adam_step(opt.options, opt.adam, params.values, opt.grads);
  return value;
}

// The training accuracy on an even sample (every k-th sentence, at most 2,000): a check that
// the model fits, not a result, and the whole set costs a forward pass per sentence.
SlotAccuracy training_sample_accuracy(const GoalDataset& data, const models::GoalModelFile& m,
                                      const std::map<std::string, int>& index) {
  std::vector<GoalExample> sample;
  const size_t stride = std::max<size_t>(1, data.train.size() / 2000);
  for (size_t i = 0; i < data.train.size(); i += stride) sample.push_back(data.train[i]);
  return accuracy(sample, m, index);
}

}  // namespace

namespace {

// average = decay * average + (1 - decay) * values, starting from the first step's values.
void average_weights(std::vector<float>& average, const std::vector<float>& values, double decay) {
  if (average.empty()) {
    average = values;
    return;
  }
  const float d = static_cast<float>(decay);
  for (size_t i = 0; i < values.size(); ++i) average[i] = d * average[i] + (1 - d) * values[i];
}

}  // namespace

namespace {

// One member's training: Adam from the seed's initialisation; its final smoothed loss.
double train_member(models::GoalParameters& params, const GoalDataset& data, const std::vector<Sentence>& sentences,
                    const GoalTrainOptions& o, uint64_t seed, ProgressBar& bar, uint64_t steps_before) {
  initialise_goal_parameters(params, seed);
  GoalTrainOptions member = o;
  member.seed = seed;
  GoalOptimiser optimiser(member, params.values.size());
  GoalBatchSampler sampler(data.train.size(), seed);
  double loss_avg = 0;
  std::vector<float> average;
  for (int step = 0; step < o.steps; ++step) {
    const double loss =
        goal_train_step(optimiser, params, sampler.next(data, sentences, o.batch), seed + static_cast<uint64_t>(step));
    loss_avg = step == 0 ? loss : 0.98 * loss_avg + 0.02 * loss;
    if (o.ema_decay > 0) average_weights(average, params.values, o.ema_decay);
    bar.update(steps_before + static_cast<uint64_t>(step + 1));
  }
  if (!average.empty()) params.values = average;
  return loss_avg;
}

}  // namespace

GoalTrainResult train_goal_parser(const GoalDataset& data, const models::WordVectors& vectors,
                                  const GoalTrainOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (data.train.empty()) throw Error("goal parser: no training sentences");
  if (o.members < 1) throw Error("goal parser: members must be at least 1, not " + std::to_string(o.members));
  if (o.threads < 1 || o.threads > 256)
    throw Error("goal parser: threads must be 1-256, not " + std::to_string(o.threads));
  const models::ScopedThreads threads(o.threads);
  const FixedGemmBlocking blocking;  // the same weights on every CPU
  models::GoalModelConfig config;
  config.token_dim = vectors.dim();
  GoalTrainResult r{models::GoalModelFile(config), {}, {}, 0, 0};
  models::GoalModelFile& m = r.model;
  m.vocabulary = data.vocabulary;
  build_token_table(m, data, vectors);
  std::map<std::string, int> index;
  for (size_t i = 0; i < m.tokens.size(); ++i) index[m.tokens[i]] = static_cast<int>(i);
  std::vector<Sentence> sentences;
  for (const auto& e : data.train) sentences.push_back(read_sentence(e.text, m, index));

  const auto steps = static_cast<uint64_t>(o.steps);
  ProgressBar bar("goal parser", steps * static_cast<uint64_t>(o.members), ProgressBar::Unit::kItems, "steps");
  if (!o.progress) bar.set_enabled(false);
  m.ensemble.assign(static_cast<size_t>(o.members - 1), models::GoalParameters(config));
  for (int k = 0; k < o.members; ++k) {
    models::GoalParameters& p = k == 0 ? m.params : m.ensemble[static_cast<size_t>(k - 1)];
    r.final_loss +=
        train_member(p, data, sentences, o, o.seed + static_cast<uint64_t>(k), bar, steps * static_cast<uint64_t>(k)) /
        o.members;
  }
  bar.finish();
  r.train = training_sample_accuracy(data, m, index);
  r.test = accuracy(data.test, m, index);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gnnav::train
