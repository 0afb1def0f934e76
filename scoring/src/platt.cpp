#include "gnnav/scoring/platt.h"

#include <ceres/ceres.h>

#include <cmath>

namespace gnnav::scoring {

namespace {

class PlattLoss final : public ceres::FirstOrderFunction {
 public:
  PlattLoss(const std::vector<double>& s, const std::vector<double>& t) : s_(s), t_(t) {}
  bool Evaluate(const double* p, double* cost, double* grad) const override {
    double c = 0, ga = 0, gb = 0;
    for (size_t i = 0; i < s_.size(); ++i) {
      const double z = p[0] * s_[i] + p[1];
      // log-loss of sigmoid(z) against target t, stable for large |z|
      c += std::max(z, 0.0) - z * t_[i] + std::log1p(std::exp(-std::abs(z)));
      const double d = 1.0 / (1.0 + std::exp(-z)) - t_[i];
      ga += d * s_[i];
      gb += d;
    }
    cost[0] = c;
    if (grad != nullptr) {
      grad[0] = ga;
      grad[1] = gb;
    }
    return std::isfinite(c);
  }
  int NumParameters() const override { return 2; }

 private:
  const std::vector<double>& s_;
  std::vector<double> t_;
};

}  // namespace

PlattSummary fit_platt(const std::vector<double>& raw, const std::vector<float>& labels) {
  // Fit on standardised scores (heuristic scores can be 1e-6 or 1e4 in scale, which the solver
  // handles badly), then fold the scaling back into a and b.
  std::vector<double> squashed(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) squashed[i] = models::Calibration::compress(raw[i]);
  double mean = 0, var = 0;
  for (double s : squashed) mean += s;
  mean /= std::max<size_t>(raw.size(), 1);
  for (double s : squashed) var += (s - mean) * (s - mean);
  const double sd = raw.size() > 1 && var > 0 ? std::sqrt(var / static_cast<double>(raw.size())) : 1.0;
  std::vector<double> scores(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) scores[i] = (squashed[i] - mean) / sd;
  double pos = 0;
  for (float y : labels) pos += y > 0.5f ? 1 : 0;
  const double neg = static_cast<double>(labels.size()) - pos;
  std::vector<double> targets(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) targets[i] = labels[i] > 0.5f ? (pos + 1) / (pos + 2) : 1 / (neg + 2);
  double params[2] = {1.0, 0.0};
  ceres::GradientProblem problem(new PlattLoss(scores, targets));
  ceres::GradientProblemSolver::Options options;
  options.max_num_iterations = 200;
  options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, params, &summary);
  PlattSummary out;
  out.calibration = {params[0] / sd, params[1] - params[0] * mean / sd};
  out.initial_loss = summary.initial_cost;
  out.final_loss = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!std::isfinite(params[0]) || !std::isfinite(params[1])) out.calibration = {1.0, 0.0};
  return out;
}

}  // namespace gnnav::scoring
