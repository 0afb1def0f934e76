#include "gnnav/train/support_targets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gnnav/common/random.h"
#include "gnnav/dataset/predicates.h"

namespace gnnav::train {
namespace {

using Strengths = std::vector<std::map<uint32_t, double>>;  // per subject: object -> S

// S(t -> f) for every subject, from the counts of the given edges.
Strengths support_strengths(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids, double any_weight) {
  std::vector<double> weight(g.predicates.size(), 0.0);
  for (size_t p = 0; p < g.predicates.size(); ++p)
    weight[p] = g.predicates[p] == "(any)" ? any_weight : is_support_predicate(g.predicates[p]) ? 1.0 : 0.0;
  const bool directed = g.edge_count_forward.size() == g.edge_count_value.size();
  Strengths s(g.num_nodes());
  for (uint32_t e : edge_ids) {
    const auto [u, v] = g.edges[e];
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k) {
      const double w = weight[g.edge_count_predicate[k]];
      if (w == 0) continue;
      const double all = static_cast<double>(g.edge_count_value[k]);
      const double forward = directed ? static_cast<double>(g.edge_count_forward[k]) : all;
      const double backward = directed ? all - forward : all;
      if (forward > 0) s[u][v] += w * forward;
      if (backward > 0) s[v][u] += w * backward;
    }
  }
  return s;
}

}  // namespace

bool is_support_predicate(const std::string& name) {
  const auto list = dataset::default_support_predicates();
  return std::find(list.begin(), list.end(), name) != list.end();
}

SupportLists support_lists(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                           const SupportTargetOptions& opt) {
  const Strengths strengths = support_strengths(g, edge_ids, opt.any_weight);
  const uint32_t n = g.num_nodes();
  const bool all = n <= opt.all_candidates_up_to;
  Rng rng(opt.seed);
  SupportLists out;
  out.lists.begin.push_back(0);
  for (uint32_t t = 0; t < n; ++t) {
    double total = 0;
    for (const auto& [f, s] : strengths[t]) total += s;
    if (total < opt.min_total) continue;
    std::set<uint32_t> candidates;
    if (all) {
      for (uint32_t f = 0; f < n; ++f)
        if (f != t) candidates.insert(f);
    } else {
      for (const auto& [f, s] : strengths[t]) candidates.insert(f);
      for (uint32_t i = 0; i < opt.negatives; ++i)
        if (const auto f = static_cast<uint32_t>(rng.below(n)); f != t) candidates.insert(f);
    }
    for (uint32_t f : candidates) {
      const auto it = strengths[t].find(f);
      out.targets.push_back(static_cast<int32_t>(t));
      out.candidates.push_back(static_cast<int32_t>(f));
      out.lists.q.push_back(it == strengths[t].end() ? 0.0f : static_cast<float>(it->second / total));
    }
    out.lists.begin.push_back(static_cast<int32_t>(out.targets.size()));
    out.lists.weight.push_back(static_cast<float>(std::log1p(total)));
    out.subjects.push_back(static_cast<int32_t>(t));
  }
  return out;
}

}  // namespace gnnav::train
