#include "gnnav/train/trainer.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_set>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/random.h"
#include "gnnav/models/gat_model.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/train/checkpoint.h"
#include "gnnav/train/heuristics.h"
#include "gnnav/train/metrics.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {

namespace {

using Pairs = std::vector<std::array<int32_t, 2>>;
using Edges = std::vector<std::array<uint32_t, 2>>;

// Glorot-uniform weights and attention vectors (as GATConv), zero GAT biases; the predictor's
// linear layers as torch.nn.Linear (uniform in +-1/sqrt(fan_in)); the embedding uniform +-0.1.
void initialise(models::ModelParameters& p, Rng& rng) {
  auto fill = [&](const std::string& name, double bound) {
    auto t = p.tensor(name);
    for (Eigen::Index i = 0; i < t.size(); ++i)
      t.data()[i] = static_cast<float>((2 * rng.uniform_double() - 1) * bound);
  };
  for (const auto& spec : p.layout.tensors()) {
    const std::string& n = spec.name;
    if (n == "embedding")
      fill(n, 0.1);
    else if (n.find(".bias") != std::string::npos && n.rfind("gat.", 0) == 0)
      p.tensor(n).setZero();
    else if (n.rfind("gat.", 0) == 0)
      fill(n, std::sqrt(6.0 / (spec.rows + spec.cols)));
    else if (n.rfind("predictor.fc1", 0) == 0)
      fill(n, 1.0 / std::sqrt(static_cast<double>(p.layout.at("predictor.fc1.weight").rows)));
    else if (n.rfind("predictor.fc2", 0) == 0)
      fill(n, 1.0 / std::sqrt(static_cast<double>(p.layout.at("predictor.fc2.weight").rows)));
    else if (n.rfind("support.", 0) == 0)
      fill(n, 1.0 / std::sqrt(static_cast<double>(spec.rows)));
  }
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
  return {accuracy_at_half(p, y), roc_auc(scores, y), average_precision(scores, y)};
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
}

TrainResult train_link_predictor(const dataset::CooccurrenceGraph& g, const models::WordVectors* vectors,
                                 const TrainOptions& opt) {
  opt.validate();
  models::ModelConfig config = opt.model;
  const int32_t n = static_cast<int32_t>(g.num_nodes());
  config.num_nodes = n;
  if (config.uses_glove()) {
    if (vectors == nullptr)
      throw Error("train: GloVe features need word vectors (--embeddings FILE), or use --features learned");
    config.glove_dim = vectors->dim();
  }
  config.validate();
  const auto& split = g.split;
  if (split.train_edges.empty() || split.val_edges.empty() || split.test_edges.empty())
    throw Error("train: the graph's link split has an empty train, validation or test part (graph too small?)");
  omp_set_num_threads(std::max(1, opt.threads));
  Eigen::setNbThreads(std::max(1, opt.threads));

  TrainResult r(config);
  models::ModelFile& model = r.model;
  model.vocabulary = g.categories;
  if (config.uses_glove()) model.node_features = vectors->features(g.categories, &r.missing_vectors);
  const models::Matrix<float> no_features;
  const models::Matrix<float>& glove = config.uses_glove() ? model.node_features : no_features;

  const Edges train_edges = edges_of(g, split.train_edges), val_edges = edges_of(g, split.val_edges),
              test_edges = edges_of(g, split.test_edges);
  const auto mg_train = models::MessageGraph::from_undirected(n, train_edges, config.self_loops);
  const auto& mg_test = mg_train;
  const auto mg_alone = models::MessageGraph::from_undirected(n, {}, config.self_loops);
  SupportLists support;
  if (config.has_support_head()) {
    support = support_lists(g, split.train_edges, opt.support);
    if (support.lists.lists() == 0)
      throw Error(
          "train: the support head has nothing to learn: no category has support relationships (on, in, ...) on the "
          "training edges");
  }

  Pairs val_pairs = as_pairs(val_edges), test_pairs = as_pairs(test_edges);
  for (const auto& [u, v] : split.val_negatives)
    val_pairs.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  for (const auto& [u, v] : split.test_negatives)
    test_pairs.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  const std::vector<float> val_y = labels(val_edges.size(), split.val_negatives.size());
  const std::vector<float> test_y = labels(test_edges.size(), split.test_negatives.size());

  std::unordered_set<uint64_t> train_set;
  for (const auto& [u, v] : train_edges) train_set.insert((uint64_t{u} << 32) | v);
  const Pairs train_pos = as_pairs(train_edges);
  const std::vector<float> train_y = labels(train_pos.size(), train_pos.size());
  std::vector<float> batch_y;

  Rng rng(opt.seed);
  initialise(model.params, rng);
  Adam adam(model.params.values.size(), opt.adam);
  std::vector<float> grads(model.params.values.size());
  std::vector<float> best = model.params.values;
  double best_auc = -1;
  int since_best = 0;
  std::vector<double> epoch_seconds;
  Tape<float> tape(/*training=*/true, opt.seed);

  // What a checkpoint belongs to: the graph, its split, the features and every option that
  // changes the arithmetic (not --epochs: a resumed run may train longer).
  const std::string fingerprint = [&] {
    uint64_t h = fnv1a64(config.to_json());
    auto add = [&](const void* p, size_t bytes) {
      h = fnv1a64(std::string_view(static_cast<const char*>(p), bytes), h);
    };
    for (const auto& e : train_edges) add(e.data(), sizeof e);
    for (const auto& e : val_edges) add(e.data(), sizeof e);
    if (glove.size() > 0) add(glove.data(), static_cast<size_t>(glove.size()) * sizeof(float));
    const double numbers[] = {opt.adam.lr,           opt.adam.beta1,         opt.adam.beta2,     opt.adam.eps,
                              opt.adam.weight_decay, opt.supervision_ratio,  opt.support_weight, opt.support.any_weight,
                              opt.support.min_total, opt.support.kind_weight};
    add(numbers, sizeof numbers);
    const uint64_t ints[] = {opt.seed, static_cast<uint64_t>(opt.patience), static_cast<uint64_t>(opt.threads),
                             opt.keep_last ? 1u : 0u};
    add(ints, sizeof ints);
    return hex64(h);
  }();
  int first_epoch = 1;
  bool stopped = false;
  if (opt.resume) {
    if (opt.checkpoint_dir.empty()) throw Error("train: --resume needs the checkpoint directory");
    if (auto st = load_checkpoint(opt.checkpoint_dir)) {
      if (st->fingerprint != fingerprint)
        throw Error(checkpoint_path(opt.checkpoint_dir).string() +
                    ": made with other data or options; not resuming (remove it to start over)");
      if (st->params.size() != model.params.values.size() || st->best.size() != st->params.size())
        throw Error(checkpoint_path(opt.checkpoint_dir).string() + ": the parameter count does not match the model");
      model.params.values = st->params;
      best = st->best;
      adam.restore(st->adam_m, st->adam_v, st->adam_t);
      rng = Rng::from_state(st->rng);
      best_auc = st->best_auc;
      since_best = st->since_best;
      r.best_epoch = st->best_epoch;
      r.log = st->log;
      r.epochs_run = st->epoch;
      first_epoch = st->epoch + 1;
      stopped = st->stopped;
    }
  }
  auto checkpoint = [&](int epoch, bool done) {
    if (opt.checkpoint_dir.empty()) return;
    TrainingState st;
    st.epoch = epoch;
    st.stopped = done;
    st.params = model.params.values;
    st.best = best;
    st.adam_m = adam.first_moment();
    st.adam_v = adam.second_moment();
    st.adam_t = adam.steps();
    st.rng = rng.state();
    st.best_auc = best_auc;
    st.since_best = since_best;
    st.best_epoch = r.best_epoch;
    st.log = r.log;
    st.fingerprint = fingerprint;
    save_checkpoint(opt.checkpoint_dir, st);
  };

  for (int epoch = first_epoch; epoch <= opt.epochs && !stopped; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    // Targets: all training edges, or a fresh share held out of message passing.
    Pairs batch;
    models::MessageGraph held_out_graph;
    const models::MessageGraph* mg = &mg_train;
    if (opt.supervision_ratio > 0) {
      std::vector<uint32_t> order(train_edges.size());
      for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
      rng.shuffle(order);
      const size_t k =
          std::max<size_t>(1, static_cast<size_t>(opt.supervision_ratio * static_cast<double>(order.size())));
      Edges carry;
      carry.reserve(order.size() - k);
      for (size_t i = 0; i < order.size(); ++i) {
        if (i < k)
          batch.push_back(train_pos[order[i]]);
        else
          carry.push_back(train_edges[order[i]]);
      }
      held_out_graph = models::MessageGraph::from_undirected(n, carry, config.self_loops);
      mg = &held_out_graph;
    } else {
      batch = train_pos;
    }
    // Fresh negatives, as many as targets: uniform pairs that are not self loops and not
    // training edges.
    const size_t positives = batch.size();
    batch.reserve(2 * positives);
    while (batch.size() < 2 * positives) {
      uint32_t u = static_cast<uint32_t>(rng.below(static_cast<uint64_t>(n))),
               v = static_cast<uint32_t>(rng.below(static_cast<uint64_t>(n)));
      if (u == v) continue;
      if (u > v) std::swap(u, v);
      if (train_set.count((uint64_t{u} << 32) | v)) continue;
      batch.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
    }
    // One tape for all epochs: its node memory is reused (a [2E, 64] activation is 130 MB on a
    // 300k-edge graph, and fresh pages for it every epoch cost more than the arithmetic).
    tape.reset(opt.seed * 1000003u + static_cast<uint64_t>(epoch));
    const auto pv = models::bind_parameters(tape, model.params);
    const auto x =
        models::node_features(tape, config, pv, config.uses_glove() ? tape.constant_from(glove) : Tape<float>::Var{});
    const auto h = models::encode(tape, config, pv, x, *mg);
    const std::vector<float>& y = positives == train_pos.size() ? train_y : (batch_y = labels(positives, positives));
    auto loss = tape.bce_with_logits(models::score_pairs(tape, config, pv, h, batch), y);
    if (config.has_support_head())
      loss = tape.add(loss, tape.scale(support_loss(tape, config, pv, x, mg_alone, support),
                                       static_cast<float>(opt.support_weight)));
    const double loss_value = tape.value(loss)(0, 0);
    if (!std::isfinite(loss_value))
      throw Error("train: the loss became " + std::string(std::isnan(loss_value) ? "NaN" : "infinite") + " at epoch " +
                  std::to_string(epoch) + "; training diverged (try a smaller --lr)");
    tape.backward(loss);
    for (const auto& spec : model.params.layout.tensors()) {
      const auto& gm = tape.grad(tape.parameters().at(spec.name));
      std::copy(gm.data(), gm.data() + gm.size(), grads.begin() + static_cast<std::ptrdiff_t>(spec.offset));
    }
    if (!finite(grads))
      throw Error("train: a gradient became NaN or infinite at epoch " + std::to_string(epoch) +
                  "; training diverged (try a smaller --lr)");
    adam.step(model.params.values, grads);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    epoch_seconds.push_back(secs);

    const double val_auc = roc_auc(models::vocabulary_pair_logits(model.params, glove, mg_train, val_pairs), val_y);
    r.log.push_back({epoch, loss_value, val_auc, secs});
    r.epochs_run = epoch;
    // Ties go to the later epoch: on a small validation split the AUC saturates (1.0 at
    // epoch 1 happens), and the later, better-trained weights are the ones to keep.
    if (val_auc >= best_auc || opt.keep_last) {
      best_auc = val_auc;
      best = model.params.values;
      r.best_epoch = epoch;
      since_best = 0;
    } else if (++since_best >= opt.patience) {
      if (opt.on_epoch) opt.on_epoch({r.log.back(), opt.epochs, best_auc, r.best_epoch, true});
      checkpoint(epoch, true);
      break;
    }
    if (opt.checkpoint_every > 0 && epoch % opt.checkpoint_every == 0) checkpoint(epoch, false);
    if (opt.on_epoch) opt.on_epoch({r.log.back(), opt.epochs, best_auc, r.best_epoch, false});
  }
  model.params.values = best;
  r.val_auc = best_auc;
  r.support = summarise_support(model, glove, support);
  std::vector<double> sorted = epoch_seconds;
  std::sort(sorted.begin(), sorted.end());
  r.epoch_seconds_median = sorted.empty() ? 0 : sorted[sorted.size() / 2];

  // Calibrate on validation, measure on test.
  const std::vector<double> val_logits = models::vocabulary_pair_logits(model.params, glove, mg_train, val_pairs);
  r.platt = fit_platt(val_logits, val_y);
  model.calibration = r.platt.calibration;
  r.val = metrics_of(val_logits, model.calibration, val_y);
  r.test =
      metrics_of(models::vocabulary_pair_logits(model.params, glove, mg_test, test_pairs), model.calibration, test_y);

  // The heuristics on the same pairs and message edges, calibrated the same way (Platt on the
  // compressed score, which also keeps counts and products in a range a sigmoid can fit).
  const HeuristicScorer hv(n, train_edges);
  const HeuristicScorer& ht = hv;
  auto judge = [&](const std::string& name, const std::vector<double>& sv, const std::vector<double>& st) {
    const auto cal = fit_platt(sv, val_y).calibration;
    r.heuristics[name] = metrics_of(st, cal, test_y);
  };
  if (opt.heuristics == TrainOptions::Heuristics::kNone) return r;
  judge("common_neighbours", hv.common_neighbours(val_pairs), ht.common_neighbours(test_pairs));
  judge("adamic_adar", hv.adamic_adar(val_pairs), ht.adamic_adar(test_pairs));
  judge("preferential_attachment", hv.preferential_attachment(val_pairs), ht.preferential_attachment(test_pairs));
  if (opt.heuristics == TrainOptions::Heuristics::kCheap) return r;
  // Katz's damping is chosen on validation AUC among a few fractions of 1 / lambda_max.
  double best_fraction = 0.5, best_val = -1;
  for (double f : {0.05, 0.2, 0.5, 0.8}) {
    const double a = roc_auc(hv.katz(val_pairs, f), val_y);
    if (a > best_val) best_val = a, best_fraction = f;
  }
  judge("katz", hv.katz(val_pairs, best_fraction), ht.katz(test_pairs, best_fraction));
  return r;
}

}  // namespace gnnav::train
