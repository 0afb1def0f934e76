#pragma once
// The trainer's whole state between two epochs, so a killed job can resume and end with the
// same weights as one that was never interrupted: the weights, Adam's moments and step count,
// the random generator, early stopping (the best weights, their AUC and epoch, the epochs
// since), the per-epoch log, and a fingerprint of the data and options it belongs to. The
// training loop runs on this struct itself, and checkpoints save and load it as it is: stored
// as DIR/checkpoint.safetensors (tensors [1, n]; the rest as metadata), written atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/models/parameters.h"
#include "gnnav/train/adam.h"
#include "gnnav/train/epoch_log.h"

namespace gnnav::train {

struct TrainingState {
  // Zero weights in the config's layout, fresh moments, the generator seeded with `seed`.
  TrainingState(const models::ModelConfig& config, uint64_t seed)
      : params(config), adam(params.values.size()), rng(seed) {}
  int epoch = 0;                   // epochs completed
  bool stopped = false;            // early stopping has ended the run
  models::ModelParameters params;  // the current weights
  std::vector<float> best;         // the weights of the best epoch so far
  AdamState adam;
  Rng rng;  // initialisation, the supervision shuffle and the negatives
  double best_auc = -1;
  int since_best = 0, best_epoch = 0;
  std::vector<EpochLog> log;
  std::string fingerprint;
};

std::filesystem::path checkpoint_path(const std::filesystem::path& dir);
void save_checkpoint(const std::filesystem::path& dir, const TrainingState& state);
// Replaces `state` with the directory's checkpoint; false (state untouched) if it holds none,
// gnnav::Error naming the file if it is corrupt. The tensors take the file's sizes: checking
// them against the model is the caller's.
bool load_checkpoint(const std::filesystem::path& dir, TrainingState& state);

}  // namespace gnnav::train
