#pragma once
// Training the goal parser (models/goal_model.h) on its data (goal_data.h), on gnnav's tape: the
// task's softmax cross-entropy plus, for the object and the subject pointer, the cross-entropy of
// each sentence's softmax over its words and its own row against the words that name the slot
// (spread evenly over them when a slot is named twice; the own row when none does).
#include <array>
#include <string>

#include "gnnav/models/goal_model.h"
#include "gnnav/models/word_vectors.h"
#include "gnnav/train/goal_data.h"

namespace gnnav::train {

struct GoalTrainOptions {
  int steps = 3000, batch = 64;
  double lr = 0.003;
  uint64_t seed = 0;
  // The model kept is an exponential moving average of the weights with this decay (0: the last
  // step's weights).
  double ema_decay = 0;
  // An ensemble of this many models, trained one after another from seeds seed, seed + 1, ...;
  // the parser averages their probabilities (models::GoalPredictor). 1: a single model.
  int members = 1;
  // OpenMP and Eigen threads while training. Eigen's GEMM blocks by the thread count, so the
  // same seed and threads give bit-identical weights on any machine, whatever its cores.
  int threads = 2;
  bool progress = true;
};

struct SlotAccuracy {
  std::array<double, models::kGoalSlots> slot{};  // per slot of the decoded goal
  double goal = 0;                                // all three right
  int examples = 0;
};

struct GoalTrainResult {
  models::GoalModelFile model;
  SlotAccuracy train, test;            // train: on an even sample of at most 2,000 training sentences
  double final_loss = 0, seconds = 0;  // final_loss: the members' mean
};

// The token table the model carries: every word of the training sentences that GloVe has, and
// the words of every type and lexicon entry; each with its GloVe row (zero if GloVe lacks it).
GoalTrainResult train_goal_parser(const GoalDataset& data, const models::WordVectors& vectors,
                                  const GoalTrainOptions& options = {});

}  // namespace gnnav::train
