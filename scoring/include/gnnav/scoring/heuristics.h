#pragma once
// The classic link-prediction heuristics, scored on the same pairs as the model and over the
// same message-passing edges (never the edges being predicted):
//   common neighbours   |N(u) & N(v)|
//   Adamic-Adar         sum over w in N(u) & N(v) of 1 / log(deg w)
//   preferential att.   deg(u) deg(v)
//   Katz                sum_l beta^l (A^l)_uv = [(I - beta A)^-1 - I]_uv, solved with CHOLMOD
//                       (I - beta A is symmetric positive definite for beta < 1 / lambda_max)
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gnnav::scoring {

class HeuristicScorer {
 public:
  HeuristicScorer(int32_t num_nodes, const std::vector<std::array<uint32_t, 2>>& edges);
  std::vector<double> common_neighbours(const std::vector<std::array<int32_t, 2>>& pairs) const;
  std::vector<double> adamic_adar(const std::vector<std::array<int32_t, 2>>& pairs) const;
  std::vector<double> preferential_attachment(const std::vector<std::array<int32_t, 2>>& pairs) const;
  // beta as a fraction of 1 / lambda_max (the largest eigenvalue, by power iteration).
  std::vector<double> katz(const std::vector<std::array<int32_t, 2>>& pairs, double beta_fraction) const;
  double largest_eigenvalue() const { return lambda_max_; }

 private:
  std::vector<std::vector<int32_t>> adj_;  // sorted neighbour lists
  double lambda_max_ = 1;
};

}  // namespace gnnav::scoring
