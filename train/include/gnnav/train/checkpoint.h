#pragma once
// The trainer's whole state between two epochs, so a killed job can resume and end with the
// same weights as one that was never interrupted: the weights, Adam's moments and step count,
// the random generator, early stopping (the best weights, their AUC and epoch, the epochs
// since), the per-epoch log, and a fingerprint of the data and options it belongs to. Stored
// as DIR/checkpoint.safetensors (tensors [1, n]; the rest as metadata), written atomically.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/train/epoch_log.h"

namespace gnnav::train {

struct TrainingState {
  int epoch = 0;         // epochs completed
  bool stopped = false;  // early stopping has ended the run
  std::vector<float> params, best, adam_m, adam_v;
  long adam_t = 0;
  std::array<uint64_t, 4> rng{};
  double best_auc = -1;
  int since_best = 0, best_epoch = 0;
  std::vector<EpochLog> log;
  std::string fingerprint;
};

std::filesystem::path checkpoint_path(const std::filesystem::path& dir);
void save_checkpoint(const std::filesystem::path& dir, const TrainingState& state);
// nullopt if the directory holds no checkpoint; gnnav::Error naming the file if it is corrupt.
std::optional<TrainingState> load_checkpoint(const std::filesystem::path& dir);

}  // namespace gnnav::train
