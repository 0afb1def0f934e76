// The scores shared by training and evaluation: AUC, AP, accuracy, Platt calibration and the
// classic heuristics, against hand counts, scikit-learn's numbers and a dense Katz.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "gnnav/scoring/heuristics.h"
#include "gnnav/scoring/metrics.h"
#include "gnnav/scoring/platt.h"

namespace gnnav::scoring {
namespace {

TEST(Metrics, AucCountsTiesAsHalf) {
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8, 0.2, 0.1}, {1, 1, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.1, 0.2, 0.8, 0.9}, {1, 1, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.5, 0.5, 0.5, 0.5}, {1, 0, 1, 0}), 0.5);
  // pos {0.8, 0.4}, neg {0.4, 0.1}: pairs (0.8>0.4) (0.8>0.1) (0.4=0.4 half) (0.4>0.1) = 3.5 / 4
  EXPECT_DOUBLE_EQ(roc_auc({0.8, 0.4, 0.4, 0.1}, {1, 1, 0, 0}), 0.875);
}

TEST(Metrics, AveragePrecisionLikeScikitLearn) {
  // sklearn.metrics.average_precision_score([1, 0, 1, 0], [0.9, 0.8, 0.7, 0.1]) = 0.8333...
  EXPECT_NEAR(average_precision({0.9, 0.8, 0.7, 0.1}, {1, 0, 1, 0}), 5.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(average_precision({0.9, 0.8, 0.1}, {1, 1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(accuracy_at_half({0.9, 0.4, 0.6, 0.2}, {1, 1, 0, 0}), 0.5);
}

TEST(Platt, RecoversAKnownSigmoid) {
  // Labels drawn as sigmoid(2 g(z) - 1) would give a = 2, b = -1; with deterministic labels
  // (positive iff z > 0.8) the fit must put the 0.5 point between the classes.
  std::vector<double> z;
  std::vector<float> y;
  for (int i = -50; i <= 50; ++i) {
    z.push_back(i * 0.1);
    y.push_back(i * 0.1 > 0.8 ? 1.0f : 0.0f);
  }
  const auto p = fit_platt(z, y);
  EXPECT_GT(p.calibration.a, 0);
  EXPECT_LT(p.calibration.probability(0.0), 0.5);
  EXPECT_GT(p.calibration.probability(2.0), 0.5);
  EXPECT_GT(accuracy_at_half(
                [&] {
                  std::vector<double> pr;
                  for (double v : z) pr.push_back(p.calibration.probability(v));
                  return pr;
                }(),
                y),
            0.97);
  EXPECT_LT(p.final_loss, p.initial_loss);
}

TEST(Heuristics, MatchHandCountsAndADenseKatz) {
  // 0-1, 0-2, 1-2, 1-3, 2-3, 3-4: a "house"
  const std::vector<std::array<uint32_t, 2>> edges = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}, {3, 4}};
  HeuristicScorer h(5, edges);
  const std::vector<std::array<int32_t, 2>> pairs = {{0, 3}, {1, 4}, {0, 4}};
  EXPECT_EQ(h.common_neighbours(pairs), (std::vector<double>{2, 1, 0}));  // {1,2}; {3}; none
  const auto aa = h.adamic_adar(pairs);
  EXPECT_NEAR(aa[0], 2 / std::log(3.0), 1e-12);  // deg 1 = deg 2 = 3
  EXPECT_NEAR(aa[1], 1 / std::log(3.0), 1e-12);  // deg 3 = 3
  EXPECT_EQ(h.preferential_attachment(pairs), (std::vector<double>{6, 3, 2}));
  // Katz against (I - beta A)^-1 - I computed densely.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 5);
  for (const auto& [u, v] : edges) a(u, v) = a(v, u) = 1;
  const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues().maxCoeff();
  EXPECT_NEAR(h.largest_eigenvalue(), lambda, 1e-6);
  const double beta = 0.5 / lambda;
  const Eigen::MatrixXd k = (Eigen::MatrixXd::Identity(5, 5) - beta * a).inverse() - Eigen::MatrixXd::Identity(5, 5);
  const auto katz = h.katz(pairs, 0.5);
  for (size_t i = 0; i < pairs.size(); ++i) EXPECT_NEAR(katz[i], k(pairs[i][0], pairs[i][1]), 1e-6);
}

}  // namespace
}  // namespace gnnav::scoring
