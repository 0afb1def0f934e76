#pragma once
// One epoch of link-predictor training as the trainer logs it, and checkpoints keep it.

namespace gnnav::train {

struct EpochLog {
  int epoch = 0;
  double loss = 0, val_auc = 0, seconds = 0;
};

}  // namespace gnnav::train
