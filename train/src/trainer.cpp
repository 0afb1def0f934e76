#include "gnnav/train/trainer.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/key_set.h"
#include "gnnav/common/process_stats.h"
#include "gnnav/common/random.h"
#include "gnnav/models/gat_model.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/scoring/heuristics.h"
#include "gnnav/scoring/metrics.h"
#include "gnnav/train/checkpoint.h"
#include "gnnav/train/fixed_gemm_blocking.h"
#include "gnnav/train/parameter_init.h"
#include "gnnav/train/slowdown_watch.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {

namespace {

using Pairs = std::vector<std::array<int32_t, 2>>;
using Edges = std::vector<std::array<uint32_t, 2>>;

// Glorot-uniform weights and attention vectors (as GATConv), zero GAT biases; the predictor's
// linear layers as torch.nn.Linear (uniform in +-1/sqrt(fan_in)); the embedding uniform +-0.1.
void initialise_link_parameters(models::ModelParameters& p, Rng& rng) {
  const auto fan_in = [&](const char* name) { return static_cast<double>(p.layout.at(name).rows); };
  initialise_uniform(p.layout, p.values, rng, [&](const models::TensorSpec& spec) -> std::optional<double> {
    const std::string& n = spec.name;
    if (n == "embedding") return 0.1;
    if (n.find(".bias") != std::string::npos && n.rfind("gat.", 0) == 0) return std::nullopt;  // stays zero
    if (n.rfind("gat.", 0) == 0) return glorot_bound(spec);
    if (n.rfind("predictor.fc1", 0) == 0) return 1.0 / std::sqrt(fan_in("predictor.fc1.weight"));
    if (n.rfind("predictor.fc2", 0) == 0) return 1.0 / std::sqrt(fan_in("predictor.fc2.weight"));
    if (n.rfind("support.", 0) == 0) return 1.0 / std::sqrt(static_cast<double>(spec.rows));
    return std::nullopt;
  });
}

Pairs as_pairs(const Edges& e) {
  Pairs out;
  out.reserve(e.size());
  for (const auto& [u, v] : e) out.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  return out;
}

Edges edges_of(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& ids) {
  Edges out;
  out.reserve(ids.size());
  for (uint32_t e : ids) out.push_back(g.edges[e]);
  return out;
}

SplitMetrics metrics_of(const std::vector<double>& scores, const models::Calibration& cal,
                        const std::vector<float>& y) {
  std::vector<double> p(scores.size());
  for (size_t i = 0; i < scores.size(); ++i) p[i] = cal.probability(scores[i]);
  return {scoring::accuracy_at_half(p, y), scoring::roc_auc(scores, y), scoring::average_precision(scores, y)};
}

std::vector<float> labels(size_t pos, size_t neg) {
  std::vector<float> y(pos, 1.0f);
  y.resize(pos + neg, 0.0f);
  return y;
}

bool finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// The support head's share of one epoch's loss, on every category's encoding from its own
// features alone.
Tape<float>::Var support_loss(Tape<float>& tape, const models::ModelConfig& config,
                              const models::ParameterVars<int>& pv, Tape<float>::Var x,
                              const models::MessageGraph& alone, const SupportLists& lists) {
  const auto h_alone = models::encode(tape, config, pv, x, alone);
  const auto s = models::score_support(tape, config, pv, h_alone, h_alone, lists.targets, lists.candidates);
  return tape.listwise_cross_entropy(s, lists.lists);
}

// The trained head's fit on its own lists (SupportSummary).
SupportSummary summarise_support(const models::ModelFile& model, const models::Matrix<float>& glove,
                                 const SupportLists& lists) {
  SupportSummary out;
  out.lists = lists.lists.lists();
  out.rows = lists.rows();
  if (out.lists == 0) return out;
  const auto z = models::vocabulary_support_logits(model.params, glove, lists.targets, lists.candidates);
  models::Matrix<double> zm(static_cast<Eigen::Index>(z.size()), 1);
  for (size_t i = 0; i < z.size(); ++i) zm(static_cast<Eigen::Index>(i), 0) = z[i];
  models::Matrix<double> loss;
  models::listwise_cross_entropy_forward(loss, zm, lists.lists);
  out.final_loss = loss(0, 0);
  size_t hits = 0;
  for (size_t g = 0; g < out.lists; ++g) {
    const int32_t b = lists.lists.begin[g], e = lists.lists.begin[g + 1];
    int32_t top = b, best = b;
    for (int32_t i = b; i < e; ++i) {
      if (z[static_cast<size_t>(i)] > z[static_cast<size_t>(top)]) top = i;
      if (lists.lists.q[static_cast<size_t>(i)] > lists.lists.q[static_cast<size_t>(best)]) best = i;
    }
    hits += lists.lists.q[static_cast<size_t>(top)] == lists.lists.q[static_cast<size_t>(best)];
  }
  out.train_hit1 = static_cast<double>(hits) / static_cast<double>(out.lists);
  return out;
}

// --- setup ---

// The architecture as trained: the options' model on this graph and these features.
models::ModelConfig resolve_config(const dataset::CooccurrenceGraph& g, const models::WordVectors* vectors,
                                   const TrainOptions& opt) {
  opt.validate();
  models::ModelConfig config = opt.model;
  config.num_nodes = static_cast<int32_t>(g.num_nodes());
  if (config.uses_glove()) {
    if (vectors == nullptr)
      throw Error("train: GloVe features need word vectors (--embeddings FILE), or use --features learned");
    config.glove_dim = vectors->dim();
  }
  config.validate();
  const auto& split = g.split;
  if (split.train_edges.empty() || split.val_edges.empty() || split.test_edges.empty())
    throw Error("train: the graph's link split has an empty train, validation or test part (graph too small?)");
  return config;
}

// The graph's link split as the epochs and the evaluation read it. Messages pass over the
// training edges alone, for training, validation and test alike.
struct LinkSplit {
  int32_t n = 0;
  Edges train_edges, val_edges, test_edges;
  models::MessageGraph mg_train, mg_alone;  // over the training edges; over none (the support head's)
  SupportLists support;
  Pairs train_pos, val_pairs, test_pairs;  // validation and test: the positives, then the negatives
  std::vector<float> train_y, val_y, test_y;
  KeySet train_set;  // the training edges as (u << 32) | v
};

LinkSplit prepare_link_split(const dataset::CooccurrenceGraph& g, const models::ModelConfig& config,
                             const TrainOptions& opt) {
  const auto& split = g.split;
  LinkSplit s;
  s.n = config.num_nodes;
  s.train_edges = edges_of(g, split.train_edges);
  s.val_edges = edges_of(g, split.val_edges);
  s.test_edges = edges_of(g, split.test_edges);
  s.mg_train = models::MessageGraph::from_undirected(s.n, s.train_edges, config.self_loops);
  s.mg_alone = models::MessageGraph::from_undirected(s.n, {}, config.self_loops);
  if (config.has_support_head()) {
    s.support = support_lists(g, split.train_edges, opt.support);
    if (s.support.lists.lists() == 0)
      throw Error(
          "train: the support head has nothing to learn: no category has support relationships (on, in, ...) on the "
          "training edges");
  }
  s.val_pairs = as_pairs(s.val_edges);
  s.test_pairs = as_pairs(s.test_edges);
  for (const auto& [u, v] : split.val_negatives)
    s.val_pairs.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  for (const auto& [u, v] : split.test_negatives)
    s.test_pairs.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  s.val_y = labels(s.val_edges.size(), split.val_negatives.size());
  s.test_y = labels(s.test_edges.size(), split.test_negatives.size());
  std::vector<uint64_t> keys;
  keys.reserve(s.train_edges.size());
  for (const auto& [u, v] : s.train_edges) keys.push_back((uint64_t{u} << 32) | v);
  s.train_set = KeySet(keys);
  s.train_pos = as_pairs(s.train_edges);
  s.train_y = labels(s.train_pos.size(), s.train_pos.size());
  return s;
}

// What a checkpoint belongs to: the graph, its split, the features and every option that
// changes the arithmetic (not --epochs: a resumed run may train longer).
std::string checkpoint_fingerprint(const models::ModelConfig& config, const LinkSplit& s,
                                   const models::Matrix<float>& glove, const TrainOptions& opt) {
  uint64_t h = fnv1a64(config.to_json());
  auto add = [&](const void* p, size_t bytes) { h = fnv1a64(std::string_view(static_cast<const char*>(p), bytes), h); };
  for (const auto& e : s.train_edges) add(e.data(), sizeof e);
  for (const auto& e : s.val_edges) add(e.data(), sizeof e);
  if (glove.size() > 0) add(glove.data(), static_cast<size_t>(glove.size()) * sizeof(float));
  const double numbers[] = {opt.adam.lr,
                            opt.adam.beta1,
                            opt.adam.beta2,
                            opt.adam.eps,
                            opt.adam.weight_decay,
                            opt.supervision_ratio,
                            opt.support_weight,
                            opt.support.any_weight,
                            opt.support.min_total,
                            opt.support.kind_weight,
                            opt.support.affinity_weight,
                            opt.support.affinity_norm,
                            opt.support.holder_fill,
                            opt.support.holder_power,
                            opt.support.named_weight,
                            static_cast<double>(opt.support.recipe)};
  add(numbers, sizeof numbers);
  const uint64_t ints[] = {opt.seed, static_cast<uint64_t>(opt.patience), static_cast<uint64_t>(opt.threads),
                           opt.keep_last ? 1u : 0u};
  add(ints, sizeof ints);
  return hex64(h);
}

// With --resume, continues from the directory's checkpoint if it holds one (a first run has
// none), refusing one of other data or options.
void resume_from_checkpoint(const TrainOptions& opt, TrainingState& st) {
  if (!opt.resume) return;
  if (opt.checkpoint_dir.empty()) throw Error("train: --resume needs the checkpoint directory");
  const std::string fingerprint = st.fingerprint;
  const size_t count = st.params.values.size();
  if (!load_checkpoint(opt.checkpoint_dir, st)) return;
  const std::string name = checkpoint_path(opt.checkpoint_dir).string();
  if (st.fingerprint != fingerprint)
    throw Error(name + ": made with other data or options; not resuming (remove it to start over)");
  if (st.params.values.size() != count || st.best.size() != count || st.adam.m.size() != count ||
      st.adam.v.size() != count)
    throw Error(name + ": the parameter count does not match the model");
}

// --- one epoch ---

// What every epoch reads, and the buffers it reuses. One tape for all epochs: its node memory
// is reused (a [2E, 64] activation is 130 MB on a 300k-edge graph, and fresh pages for it
// every epoch cost more than the arithmetic).
struct EpochContext {
  const TrainOptions& opt;
  const models::ModelConfig& config;
  const LinkSplit& split;
  const models::Matrix<float>& glove;
  Tape<float> tape;
  std::vector<float> grads, batch_y;
};

// One epoch's targets, positives then as many negatives, and the edges that carry messages.
struct EpochTargets {
  Pairs pairs;
  size_t positives = 0;
  bool held_out = false;
  models::MessageGraph held_out_graph;  // the training edges that are not targets, when held_out
  const models::MessageGraph& messages(const LinkSplit& s) const { return held_out ? held_out_graph : s.mg_train; }
};

// Targets: all training edges, or a fresh share held out of message passing.
EpochTargets draw_positives(const EpochContext& c, Rng& rng) {
  const LinkSplit& s = c.split;
  EpochTargets t;
  if (c.opt.supervision_ratio > 0) {
    std::vector<uint32_t> order(s.train_edges.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    rng.shuffle(order);
    const size_t k =
        std::max<size_t>(1, static_cast<size_t>(c.opt.supervision_ratio * static_cast<double>(order.size())));
    Edges carry;
    carry.reserve(order.size() - k);
    for (size_t i = 0; i < order.size(); ++i) {
      if (i < k)
        t.pairs.push_back(s.train_pos[order[i]]);
      else
        carry.push_back(s.train_edges[order[i]]);
    }
    t.held_out_graph = models::MessageGraph::from_undirected(s.n, carry, c.config.self_loops);
    t.held_out = true;
  } else {
    t.pairs = s.train_pos;
  }
  t.positives = t.pairs.size();
  return t;
}

// A candidate negative drawn ahead of its test, and the generator's state right after it.
struct DrawnPair {
  uint32_t u = 0, v = 0;
  Rng after{0};
};

// Fresh negatives, as many as targets: uniform pairs that are not self loops and not training
// edges. Each test of the training set is a cache miss, so candidates are drawn kAhead in front
// of their test and their slots prefetched; `rng` is left at the state after the last candidate
// tested, where drawing and testing one at a time leaves it: the same pairs, the same stream.
void add_negatives(EpochTargets& t, const LinkSplit& s, Rng& rng) {
  constexpr size_t kAhead = 16;
  const auto n = static_cast<uint64_t>(s.n);
  Rng ahead = rng;
  const auto draw = [&](DrawnPair& c) {
    c.u = static_cast<uint32_t>(ahead.below(n));
    c.v = static_cast<uint32_t>(ahead.below(n));
    if (c.u > c.v) std::swap(c.u, c.v);
    c.after = ahead;
    s.train_set.prefetch((uint64_t{c.u} << 32) | c.v);
  };
  std::array<DrawnPair, kAhead> ring;
  for (DrawnPair& c : ring) draw(c);
  t.pairs.reserve(2 * t.positives);
  for (size_t next = 0; t.pairs.size() < 2 * t.positives; next = (next + 1) % kAhead) {
    const DrawnPair c = ring[next];
    draw(ring[next]);
    rng = c.after;
    if (c.u == c.v || s.train_set.contains((uint64_t{c.u} << 32) | c.v)) continue;
    t.pairs.push_back({static_cast<int32_t>(c.u), static_cast<int32_t>(c.v)});
  }
}

// The mean BCE of the pairs' link logits: the predictor and the loss fused into one pass
// (link_loss.h) where score_pairs would run the tiled MLP, the same values either way.
Tape<float>::Var link_loss(Tape<float>& tape, const models::ModelConfig& c,
                           const models::ParameterVars<Tape<float>::Var>& p, Tape<float>::Var h,
                           const std::vector<std::array<int32_t, 2>>& pairs, const std::vector<float>& y) {
  if (c.predictor == models::ModelConfig::Predictor::kMlp && pairs.size() >= models::kTiledPairs)
    return tape.pair_mlp_bce(h, pairs, p.fc1_w, p.fc1_b, p.fc2_w, p.fc2_b, y);
  return tape.bce_with_logits(models::score_pairs(tape, c, p, h, pairs), y);
}

// Forward, backward and one Adam step on the epoch's targets; returns the loss before the step.
double train_step(EpochContext& c, TrainingState& st, const EpochTargets& t, int epoch) {
  Tape<float>& tape = c.tape;
  tape.reset(c.opt.seed * 1000003u + static_cast<uint64_t>(epoch));
  const auto pv = models::bind_parameters(tape, st.params);
  const auto x = models::node_features(tape, c.config, pv,
                                       c.config.uses_glove() ? tape.constant_from(c.glove) : Tape<float>::Var{});
  const auto h = models::encode(tape, c.config, pv, x, t.messages(c.split));
  const std::vector<float>& y =
      t.positives == c.split.train_pos.size() ? c.split.train_y : (c.batch_y = labels(t.positives, t.positives));
  auto loss = link_loss(tape, c.config, pv, h, t.pairs, y);
  if (c.config.has_support_head())
    loss = tape.add(loss, tape.scale(support_loss(tape, c.config, pv, x, c.split.mg_alone, c.split.support),
                                     static_cast<float>(c.opt.support_weight)));
  const double loss_value = tape.value(loss)(0, 0);
  if (!std::isfinite(loss_value))
    throw Error("train: the loss became " + std::string(std::isnan(loss_value) ? "NaN" : "infinite") + " at epoch " +
                std::to_string(epoch) + "; training diverged (try a smaller --lr)");
  tape.backward(loss);
  tape.gradients_into(st.params.layout, c.grads);
  if (!finite(c.grads))
    throw Error("train: a gradient became NaN or infinite at epoch " + std::to_string(epoch) +
                "; training diverged (try a smaller --lr)");
  adam_step(c.opt.adam, st.adam, st.params.values, c.grads);
  return loss_value;
}

// Keeps the epoch's weights if they are the best so far; true when early stopping ends the run.
// Ties go to the later epoch: on a small validation split the AUC saturates (1.0 at epoch 1
// happens), and the later, better-trained weights are the ones to keep.
bool stops_early(TrainingState& st, const TrainOptions& opt, double val_auc) {
  if (val_auc >= st.best_auc || opt.keep_last) {
    st.best_auc = val_auc;
    st.best = st.params.values;
    st.best_epoch = st.epoch;
    st.since_best = 0;
    return false;
  }
  return ++st.since_best >= opt.patience;
}

void save_training_state(const TrainOptions& opt, const TrainingState& st) {
  if (!opt.checkpoint_dir.empty()) save_checkpoint(opt.checkpoint_dir, st);
}

void report_epoch(const TrainOptions& opt, const TrainingState& st) {
  if (opt.on_epoch) opt.on_epoch({st.log.back(), opt.epochs, st.best_auc, st.best_epoch, st.stopped});
}

// What each epoch of a run cost: its seconds and minor page faults (the training step alone).
struct EpochCosts {
  std::vector<double> seconds;
  std::vector<uint64_t> page_faults;
};

// The epochs after the state's last one, to opt.epochs or early stopping.
EpochCosts run_epochs(EpochContext& c, TrainingState& st, double& slowdown) {
  EpochCosts costs;
  SlowdownWatch watch;
  for (int epoch = st.epoch + 1; epoch <= c.opt.epochs && !st.stopped; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t faults0 = minor_page_faults();
    EpochTargets targets = draw_positives(c, st.rng);
    add_negatives(targets, c.split, st.rng);
    const double loss = train_step(c, st, targets, epoch);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    costs.page_faults.push_back(minor_page_faults() - faults0);
    costs.seconds.push_back(secs);
    if (const double f = watch.add(secs); f > 0) {
      slowdown = f;
      if (c.opt.on_slowdown) c.opt.on_slowdown({epoch, f, watch.fastest(), watch.current()});
    }
    const double val_auc = scoring::roc_auc(
        models::vocabulary_pair_logits(st.params, c.glove, c.split.mg_train, c.split.val_pairs), c.split.val_y);
    st.log.push_back({epoch, loss, val_auc, secs});
    st.epoch = epoch;
    st.stopped = stops_early(st, c.opt, val_auc);
    if (st.stopped) {
      report_epoch(c.opt, st);
      save_training_state(c.opt, st);
    } else {
      if (epoch % c.opt.checkpoint_every == 0) save_training_state(c.opt, st);
      report_epoch(c.opt, st);
    }
  }
  return costs;
}

template <class T>
T median_of(std::vector<T> v) {
  if (v.empty()) return T{};
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// --- the result ---

// The best epoch's weights, and what the run did.
void take_best_epoch(TrainResult& r, TrainingState& st, const EpochCosts& costs) {
  r.model.params.values = std::move(st.best);
  r.val_auc = st.best_auc;
  r.best_epoch = st.best_epoch;
  r.epochs_run = st.epoch;
  r.log = std::move(st.log);
  r.epoch_seconds_median = median_of(costs.seconds);
  if (!costs.page_faults.empty()) {
    r.first_epoch_page_faults = costs.page_faults.front();
    r.later_epoch_page_faults_median =
        median_of(std::vector<uint64_t>(costs.page_faults.begin() + 1, costs.page_faults.end()));
  }
}

// Calibrate on validation, measure on test.
void calibrate_and_test(TrainResult& r, const LinkSplit& s, const models::Matrix<float>& glove) {
  models::ModelFile& model = r.model;
  const std::vector<double> val_logits = models::vocabulary_pair_logits(model.params, glove, s.mg_train, s.val_pairs);
  r.platt = scoring::fit_platt(val_logits, s.val_y);
  model.calibration = r.platt.calibration;
  r.val = metrics_of(val_logits, model.calibration, s.val_y);
  r.test = metrics_of(models::vocabulary_pair_logits(model.params, glove, s.mg_train, s.test_pairs), model.calibration,
                      s.test_y);
}

// The heuristics on the same pairs and message edges, calibrated the same way (Platt on the
// compressed score, which also keeps counts and products in a range a sigmoid can fit).
void score_heuristics(TrainResult& r, const LinkSplit& s, TrainOptions::Heuristics which) {
  if (which == TrainOptions::Heuristics::kNone) return;
  const scoring::HeuristicScorer hs(s.n, s.train_edges);
  auto judge = [&](const std::string& name, const std::vector<double>& sv, const std::vector<double>& st) {
    const auto cal = scoring::fit_platt(sv, s.val_y).calibration;
    r.heuristics[name] = metrics_of(st, cal, s.test_y);
  };
  judge("common_neighbours", hs.common_neighbours(s.val_pairs), hs.common_neighbours(s.test_pairs));
  judge("adamic_adar", hs.adamic_adar(s.val_pairs), hs.adamic_adar(s.test_pairs));
  judge("preferential_attachment", hs.preferential_attachment(s.val_pairs), hs.preferential_attachment(s.test_pairs));
  if (which == TrainOptions::Heuristics::kCheap) return;
  // Katz's damping is chosen on validation AUC among a few fractions of 1 / lambda_max.
  double best_fraction = 0.5, best_val = -1;
  for (double f : {0.05, 0.2, 0.5, 0.8}) {
    const double a = scoring::roc_auc(hs.katz(s.val_pairs, f), s.val_y);
    if (a > best_val) best_val = a, best_fraction = f;
  }
  judge("katz", hs.katz(s.val_pairs, best_fraction), hs.katz(s.test_pairs, best_fraction));
}

}  // namespace

void TrainOptions::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw Error(std::string("train options: ") + what);
  };
  need(epochs >= 1 && patience >= 1, "epochs and patience must be at least 1");
  need(checkpoint_every >= 1, "checkpoint_every must be at least 1");
  need(threads >= 1 && threads <= 256, "threads must be 1-256");
  need(supervision_ratio >= 0 && supervision_ratio <= 0.9, "supervision_ratio must be in [0, 0.9]");
  need(adam.lr > 0 && std::isfinite(adam.lr), "the learning rate must be a positive number");
  need(adam.weight_decay >= 0 && support_weight >= 0, "weight_decay and support_weight must not be negative");
  need(support.kind_weight >= 0 && support.kind_weight <= 1 && support.any_weight >= 0 && support.any_weight <= 1,
       "the support kind and any weights must be in [0, 1]");
  need(support.affinity_weight >= 0 && support.affinity_weight <= 10 && support.affinity_norm >= 0 &&
           support.affinity_norm <= 10 && support.holder_fill >= 0 && support.holder_fill <= 100 &&
           support.holder_power >= 0 && support.holder_power <= 10 && support.named_weight >= 0 &&
           support.named_weight <= 10,
       "the support affinity weight, norm, holder power and named weight must be in [0, 10], the holder fill in [0, "
       "100]");
}

TrainResult train_link_predictor(const dataset::CooccurrenceGraph& g, const models::WordVectors* vectors,
                                 const TrainOptions& opt) {
  const models::ModelConfig config = resolve_config(g, vectors, opt);
  omp_set_num_threads(std::max(1, opt.threads));
  Eigen::setNbThreads(std::max(1, opt.threads));
  const FixedGemmBlocking blocking;  // the same weights on every CPU

  TrainResult r(config);
  r.model.vocabulary = g.categories;
  if (config.uses_glove()) r.model.node_features = vectors->features(g.categories, &r.missing_vectors);
  const models::Matrix<float> no_features;
  const models::Matrix<float>& glove = config.uses_glove() ? r.model.node_features : no_features;
  const LinkSplit split = prepare_link_split(g, config, opt);

  TrainingState st(config, opt.seed);
  initialise_link_parameters(st.params, st.rng);
  st.best = st.params.values;
  st.fingerprint = checkpoint_fingerprint(config, split, glove, opt);
  resume_from_checkpoint(opt, st);
  EpochContext context{opt, config, split, glove, Tape<float>(/*training=*/true, opt.seed), {}, {}};
  context.grads.resize(st.params.values.size());
  take_best_epoch(r, st, run_epochs(context, st, r.slowdown));

  r.support = summarise_support(r.model, glove, split.support);
  calibrate_and_test(r, split, glove);
  score_heuristics(r, split, opt.heuristics);
  return r;
}

}  // namespace gnnav::train
