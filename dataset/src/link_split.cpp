#include "gnnav/dataset/link_split.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_set>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"

namespace gnnav::dataset {

std::array<double, 3> parse_split_fractions(const std::string& spec) {
  std::array<double, 3> f{};
  size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    size_t slash = spec.find('/', pos);
    if ((i < 2) != (slash != std::string::npos))
      throw Error("--split: expected three fractions train/val/test such as 0.85/0.05/0.10, got '" + spec + "'");
    std::string part = spec.substr(pos, slash == std::string::npos ? std::string::npos : slash - pos);
    char* end = nullptr;
    f[i] = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !(f[i] >= 0.0 && f[i] <= 1.0))
      throw Error("--split: '" + part + "' is not a fraction between 0 and 1 (in '" + spec + "')");
    pos = slash + 1;
  }
  if (std::fabs(f[0] + f[1] + f[2] - 1.0) > 1e-6)
    throw Error("--split: the fractions must add up to 1, got '" + spec + "'");
  return f;
}

LinkSplit make_link_split(const CooccurrenceGraph& g, double train, double val, double test, uint64_t seed) {
  if (std::fabs(train + val + test - 1.0) > 1e-6 || train < 0 || val < 0 || test < 0)
    throw Error("link split: fractions must be non-negative and add up to 1");
  LinkSplit s;
  s.train_fraction = train;
  s.val_fraction = val;
  s.test_fraction = test;
  s.seed = seed;
  const uint64_t ne = g.num_edges();
  Rng rng(seed);
  std::vector<uint32_t> perm(ne);
  for (uint32_t e = 0; e < ne; ++e) perm[e] = e;
  rng.shuffle(perm);
  const uint64_t n_val = static_cast<uint64_t>(std::floor(val * static_cast<double>(ne)));
  const uint64_t n_test = static_cast<uint64_t>(std::floor(test * static_cast<double>(ne)));
  s.val_edges.assign(perm.begin(), perm.begin() + static_cast<std::ptrdiff_t>(n_val));
  s.test_edges.assign(perm.begin() + static_cast<std::ptrdiff_t>(n_val),
                      perm.begin() + static_cast<std::ptrdiff_t>(n_val + n_test));
  s.train_edges.assign(perm.begin() + static_cast<std::ptrdiff_t>(n_val + n_test), perm.end());
  std::sort(s.val_edges.begin(), s.val_edges.end());
  std::sort(s.test_edges.begin(), s.test_edges.end());
  std::sort(s.train_edges.begin(), s.train_edges.end());

  const uint64_t n = g.num_nodes();
  const uint64_t need = n_val + n_test;
  const uint64_t pairs = n * (n - (n > 0 ? 1 : 0)) / 2;
  const uint64_t free_pairs = pairs - ne;
  if (need > free_pairs)
    throw Error("link split: the graph has " + std::to_string(free_pairs) + " non-edges but " + std::to_string(need) +
                " negatives are needed (too dense or too small)");
  std::vector<std::array<uint32_t, 2>> neg;
  neg.reserve(need);
  if (free_pairs < 4 * need) {
    // Dense graph: rejection would crawl, so draw from the explicit list of non-edges.
    std::vector<std::array<uint32_t, 2>> all;
    for (uint32_t u = 0; u < n; ++u)
      for (uint32_t v = u + 1; v < n; ++v)
        if (!g.find_edge(u, v)) all.push_back({u, v});
    for (uint64_t i = 0; i < need; ++i) {
      uint64_t j = i + rng.below(all.size() - i);
      std::swap(all[i], all[j]);
      neg.push_back(all[i]);
    }
  } else {
    std::unordered_set<uint64_t> taken;
    while (neg.size() < need) {
      uint32_t u = static_cast<uint32_t>(rng.below(n)), v = static_cast<uint32_t>(rng.below(n));
      if (u == v) continue;
      if (u > v) std::swap(u, v);
      if (g.find_edge(u, v)) continue;
      if (!taken.insert((static_cast<uint64_t>(u) << 32) | v).second) continue;
      neg.push_back({u, v});
    }
  }
  s.val_negatives.assign(neg.begin(), neg.begin() + static_cast<std::ptrdiff_t>(n_val));
  s.test_negatives.assign(neg.begin() + static_cast<std::ptrdiff_t>(n_val), neg.end());
  return s;
}

}  // namespace gnnav::dataset
