#pragma once
// `gnnav train` as a library call: full-batch training of the GAT encoder and link predictor on
// a co-occurrence graph's stored link split, with Adam, fresh 1:1 negatives every epoch, early
// stopping on validation AUC, Platt calibration on validation, and test metrics next to the
// classic heuristics'. Protocol: messages pass over the training edges alone, for training,
// validation and test alike (the test never sees the validation edges either, so its figures
// are of the model that was selected, on edges it never saw); negatives are pairs that are not
// training edges.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "gnnav/dataset/cooccurrence_graph.h"
#include "gnnav/models/model_file.h"
#include "gnnav/models/word_vectors.h"
#include "gnnav/scoring/platt.h"
#include "gnnav/train/adam.h"
#include "gnnav/train/epoch_log.h"
#include "gnnav/train/support_targets.h"

namespace gnnav::train {

// What the trainer reports after each epoch (TrainOptions::on_epoch), as Ceres reports its
// iterations to a callback: the library prints nothing itself.
struct EpochProgress {
  EpochLog log;
  int epochs = 0;  // the most it will run
  double best_auc = 0;
  int best_epoch = 0;
  bool stopping_early = false;  // the last epoch: validation AUC stopped improving
};

// What the trainer reports, once, when its epochs have become several times slower than its
// fastest (TrainOptions::on_slowdown; slowdown_watch.h): its threads are starved.
struct Slowdown {
  int epoch = 0;
  double factor = 0, fastest_seconds = 0, now_seconds = 0;  // medians of 9 epochs
};

struct TrainOptions {
  static models::ModelConfig default_model() {
    models::ModelConfig c;
    c.features = models::ModelConfig::Features::kGloveAndLearned;
    return c;
  }
  // The architecture; num_nodes and glove_dim are filled in. The trainer's default features
  // are GloVe plus a learned embedding per category (better on a known vocabulary: see
  // docs/benchmarks.md); models::ModelConfig's own default, GloVe alone, is the zero-shot one.
  models::ModelConfig model = default_model();
  int epochs = 600;    // at most this many
  int patience = 150;  // stop when validation AUC has not improved for this many epochs
  // Keep the last epoch's weights, not the best validation epoch's, and never stop early: for
  // a graph whose link validation saturates long before the support head has learnt.
  bool keep_last = false;
  // Each epoch, this share of the training edges is held out of message passing and used as
  // the positives to predict (the rest carry messages). 0: every training edge both carries
  // messages and is a target, as RandomLinkSplit's default. Holding targets out keeps the
  // model from learning "predict what is already an edge", which it never sees at test time.
  double supervision_ratio = 0.0;
  AdamOptions adam;
  uint64_t seed = 0;                                   // initialisation, negatives, dropout
  int threads = 2;                                     // OpenMP and Eigen threads
  std::function<void(const EpochProgress&)> on_epoch;  // called after every epoch, if set
  std::function<void(const Slowdown&)> on_slowdown;    // called at most once per run, if set
  // Checkpoints: every `checkpoint_every` epochs the whole training state (weights, Adam's
  // moments, the random generator, early-stopping state, the log) is written atomically to
  // checkpoint_dir/checkpoint.safetensors. With `resume`, training continues from it and ends
  // with the same weights as an uninterrupted run with the same data and options (a checkpoint
  // made with other data or options is refused).
  std::string checkpoint_dir;
  int checkpoint_every = 10;
  bool resume = false;
  // Which heuristics to score beside the model: all, cheap (no Katz, whose Cholesky factor
  // fills in on large dense graphs), or none.
  enum class Heuristics { kAll, kCheap, kNone };
  Heuristics heuristics = Heuristics::kAll;
  // The graded support head, when model.support_hidden > 0: trained beside the link predictor
  // on support_lists() of the training edges, each epoch's loss being the link BCE plus
  // support_weight times the listwise cross-entropy. Targets and candidates are scored from
  // their own features (an edgeless pass; see models::score_support).
  double support_weight = 1.0;
  SupportTargetOptions support;
  // Throws gnnav::Error naming the option when a value is out of its range (epochs, patience
  // and checkpoint_every >= 1, threads 1-256, supervision_ratio in [0, 0.9], a positive
  // learning rate, non-negative weight decay and support weight, support weights in [0, 1]);
  // the model's own ranges are models::ModelConfig::validate()'s. train_link_predictor calls it.
  void validate() const;
};

// What the support head trained on and how well it fits (on its training lists: not a held-out
// measure; the held-out one is the AI2-THOR prior evaluation, `gnnav eval prior`).
struct SupportSummary {
  size_t lists = 0, rows = 0;
  double final_loss = 0;  // listwise cross-entropy at the best epoch's weights
  double train_hit1 = 0;  // share of lists whose top-scored candidate has the largest q
};

struct SplitMetrics {
  double accuracy = 0, auc = 0, ap = 0;
};

struct TrainResult {
  explicit TrainResult(const models::ModelConfig& c) : model(c) {}
  models::ModelFile model;  // the best epoch's parameters, calibrated
  std::vector<EpochLog> log;
  int epochs_run = 0, best_epoch = 0;
  double val_auc = 0;                              // at the best epoch
  SplitMetrics val, test;                          // after calibration
  std::map<std::string, SplitMetrics> heuristics;  // test metrics, calibrated on validation
  SupportSummary support;                          // lists == 0: no support head
  scoring::PlattSummary platt;
  std::vector<std::string> missing_vectors;  // categories that used the fallback feature
  double epoch_seconds_median = 0;
  // Minor page faults of the first epoch of this run and the median of the later ones: the
  // tape keeps its buffers, so after the first epoch there should be next to none.
  uint64_t first_epoch_page_faults = 0, later_epoch_page_faults_median = 0;
  double slowdown = 0;  // what on_slowdown reported (0: the epochs kept their pace)
};

// Throws gnnav::Error when the graph has no split, the features are missing, or training
// diverges (a NaN or Inf loss or gradient).
TrainResult train_link_predictor(const dataset::CooccurrenceGraph& graph, const models::WordVectors* vectors,
                                 const TrainOptions& options);

}  // namespace gnnav::train
