#pragma once
// Platt scaling: p = sigmoid(a * g(score) + b) with g = Calibration::compress, fitted on
// held-out (validation) scores by
// minimising the log-loss against Platt's smoothed targets ((N+ + 1) / (N+ + 2) for positives,
// 1 / (N- + 2) for negatives), with Ceres' gradient-based solver (L-BFGS).
#include <vector>

#include "gnnav/models/model_file.h"

namespace gnnav::scoring {

struct PlattSummary {
  models::Calibration calibration;
  double initial_loss = 0, final_loss = 0;
  int iterations = 0;
  bool converged = false;
};

PlattSummary fit_platt(const std::vector<double>& scores, const std::vector<float>& labels);

}  // namespace gnnav::scoring
