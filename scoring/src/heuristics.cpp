#include "gnnav/scoring/heuristics.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "gnnav/common/error.h"

namespace gnnav::scoring {

HeuristicScorer::HeuristicScorer(int32_t n, const std::vector<std::array<uint32_t, 2>>& edges)
    : adj_(static_cast<size_t>(n)) {
  for (const auto& [u, v] : edges) {
    if (u == v) continue;
    adj_[u].push_back(static_cast<int32_t>(v));
    adj_[v].push_back(static_cast<int32_t>(u));
  }
  for (auto& a : adj_) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // lambda_max of the adjacency by power iteration (the graph is small; 100 steps suffice).
  std::vector<double> x(static_cast<size_t>(n), 1.0), y(static_cast<size_t>(n));
  double lambda = 0;
  for (int it = 0; it < 100 && n > 0; ++it) {
    for (int32_t i = 0; i < n; ++i) {
      double s = 0;
      for (int32_t j : adj_[i]) s += x[j];
      y[i] = s;
    }
    double norm = 0;
    for (double v : y) norm += v * v;
    norm = std::sqrt(norm);
    if (norm == 0) break;
    double xn = 0;
    for (double v : x) xn += v * v;
    lambda = norm / std::sqrt(xn);
    for (int32_t i = 0; i < n; ++i) x[i] = y[i] / norm;
  }
  lambda_max_ = std::max(lambda, 1e-9);
}

namespace {
template <class F>
void for_common(const std::vector<int32_t>& a, const std::vector<int32_t>& b, F&& f) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j])
      ++i;
    else if (b[j] < a[i])
      ++j;
    else {
      f(a[i]);
      ++i;
      ++j;
    }
  }
}
}  // namespace

std::vector<double> HeuristicScorer::common_neighbours(const std::vector<std::array<int32_t, 2>>& pairs) const {
  std::vector<double> out;
  for (const auto& [u, v] : pairs) {
    double c = 0;
    for_common(adj_[u], adj_[v], [&](int32_t) { c += 1; });
    out.push_back(c);
  }
  return out;
}

std::vector<double> HeuristicScorer::adamic_adar(const std::vector<std::array<int32_t, 2>>& pairs) const {
  std::vector<double> out;
  for (const auto& [u, v] : pairs) {
    double c = 0;
    for_common(adj_[u], adj_[v], [&](int32_t w) {
      if (adj_[w].size() > 1) c += 1.0 / std::log(static_cast<double>(adj_[w].size()));
    });
    out.push_back(c);
  }
  return out;
}

std::vector<double> HeuristicScorer::preferential_attachment(const std::vector<std::array<int32_t, 2>>& pairs) const {
  std::vector<double> out;
  for (const auto& [u, v] : pairs)
    out.push_back(static_cast<double>(adj_[u].size()) * static_cast<double>(adj_[v].size()));
  return out;
}

std::vector<double> HeuristicScorer::katz(const std::vector<std::array<int32_t, 2>>& pairs,
                                          double beta_fraction) const {
  const int32_t n = static_cast<int32_t>(adj_.size());
  const double beta = beta_fraction / lambda_max_;
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  size_t nnz = static_cast<size_t>(n);
  for (const auto& a : adj_) nnz += a.size();
  // Upper triangle of M = I - beta A (stype 1: symmetric, upper part stored).
  cholmod_triplet* t =
      cholmod_allocate_triplet(static_cast<size_t>(n), static_cast<size_t>(n), nnz, 1, CHOLMOD_REAL, &c);
  auto* ti = static_cast<int*>(t->i);
  auto* tj = static_cast<int*>(t->j);
  auto* tx = static_cast<double*>(t->x);
  size_t k = 0;
  for (int32_t i = 0; i < n; ++i) {
    ti[k] = i, tj[k] = i, tx[k] = 1.0, ++k;
    for (int32_t j : adj_[i])
      if (i < j) ti[k] = i, tj[k] = j, tx[k] = -beta, ++k;
  }
  t->nnz = k;
  cholmod_sparse* m = cholmod_triplet_to_sparse(t, k, &c);
  cholmod_factor* l = cholmod_analyze(m, &c);
  cholmod_factorize(m, l, &c);
  if (c.status != CHOLMOD_OK || l->minor < static_cast<size_t>(n)) {
    cholmod_free_factor(&l, &c);
    cholmod_free_sparse(&m, &c);
    cholmod_free_triplet(&t, &c);
    cholmod_finish(&c);
    throw Error("Katz: I - beta A is not positive definite (beta too large)");
  }
  // One right-hand side e_u per distinct source u of the pairs.
  std::map<int32_t, size_t> column;
  for (const auto& pr : pairs) column.emplace(pr[0], column.size());
  cholmod_dense* b = cholmod_zeros(static_cast<size_t>(n), column.size(), CHOLMOD_REAL, &c);
  auto* bx = static_cast<double*>(b->x);
  for (const auto& [u, col] : column) bx[col * static_cast<size_t>(n) + static_cast<size_t>(u)] = 1.0;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, l, b, &c);
  const auto* xx = static_cast<const double*>(x->x);
  std::vector<double> out;
  for (const auto& [u, v] : pairs)
    out.push_back(xx[column.at(u) * static_cast<size_t>(n) + static_cast<size_t>(v)] - (u == v ? 1.0 : 0.0));
  cholmod_free_dense(&x, &c);
  cholmod_free_dense(&b, &c);
  cholmod_free_factor(&l, &c);
  cholmod_free_sparse(&m, &c);
  cholmod_free_triplet(&t, &c);
  cholmod_finish(&c);
  return out;
}

}  // namespace gnnav::scoring
