#include "gnnav/train/support_targets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gnnav/common/random.h"
#include "gnnav/dataset/predicates.h"
#include "gnnav/names/vocabulary_match.h"

namespace gnnav::train {
namespace {

using Strengths = std::vector<std::map<uint32_t, double>>;  // per subject: object -> S

// Per category, whether some count with a predicate names it (on any edge): a category only a
// pair table names (AI2-THOR's "towel holder", "stove burner") has no other support evidence.
std::vector<char> named_with_predicates(const dataset::CooccurrenceGraph& g, uint32_t any) {
  std::vector<char> named(g.num_nodes(), 0);
  for (uint32_t e = 0; e < g.num_edges(); ++e)
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k)
      if (g.edge_count_predicate[k] != any) named[g.edges[e][0]] = named[g.edges[e][1]] = 1;
  return named;
}

// For each category no count with a predicate names, the named category it is a kind of
// (names::VocabularyMatcher: "desk" -> the table, "side table" -> the table), or -1.
std::vector<int32_t> kind_proxies(const dataset::CooccurrenceGraph& g, const std::vector<char>& named) {
  std::vector<std::string> vocabulary;
  std::vector<int32_t> id_of;
  for (uint32_t c = 0; c < g.num_nodes(); ++c)
    if (named[c]) vocabulary.push_back(g.categories[c]), id_of.push_back(static_cast<int32_t>(c));
  std::vector<int32_t> proxy(g.num_nodes(), -1);
  if (vocabulary.empty()) return proxy;
  const names::NameNormalizer normalizer(nullptr, names::NameNormalizerOptions{});
  const names::VocabularyMatcher matcher(vocabulary, normalizer);
  for (uint32_t c = 0; c < g.num_nodes(); ++c) {
    if (named[c]) continue;
    const names::VocabularyMatch m = matcher.match(g.categories[c]);
    if (m.how != names::VocabularyMatch::How::kKindOf && m.how != names::VocabularyMatch::How::kHead) continue;
    const auto it = std::find(vocabulary.begin(), vocabulary.end(), m.name);
    if (it != vocabulary.end()) proxy[c] = id_of[static_cast<size_t>(it - vocabulary.begin())];
  }
  return proxy;
}

// Where no predicate names an object, what rests on the kind it is rests on it too, at
// kind_weight: S(t -> desk) += kind_weight * S(t -> table).
void inherit_from_kinds(const dataset::CooccurrenceGraph& g, const std::vector<char>& named, double kind_weight,
                        Strengths& s) {
  if (kind_weight <= 0) return;
  const std::vector<int32_t> proxy = kind_proxies(g, named);
  for (auto& row : s) {
    std::vector<std::pair<uint32_t, double>> add;
    for (uint32_t f = 0; f < proxy.size(); ++f)
      if (proxy[f] >= 0)
        if (const auto it = row.find(static_cast<uint32_t>(proxy[f])); it != row.end())
          add.emplace_back(f, kind_weight * it->second);
    for (const auto& [f, v] : add) row[f] += v;
  }
}

// S(t -> f) for every subject, from the counts of the given edges.
Strengths support_strengths(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                            double any_weight, double kind_weight) {
  std::vector<double> weight(g.predicates.size(), 0.0);
  uint32_t any = UINT32_MAX;
  for (size_t p = 0; p < g.predicates.size(); ++p) {
    if (g.predicates[p] == "(any)") any = static_cast<uint32_t>(p);
    weight[p] = is_support_predicate(g.predicates[p]) ? 1.0 : 0.0;
  }
  const std::vector<char> named = named_with_predicates(g, any);
  const bool directed = g.edge_count_forward.size() == g.edge_count_value.size();
  Strengths s(g.num_nodes());
  for (uint32_t e : edge_ids) {
    const auto [u, v] = g.edges[e];
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k) {
      const bool is_any = g.edge_count_predicate[k] == any;
      // (any) fills in for an object that no count with a predicate names.
      const double w_uv = is_any ? (named[v] ? 0.0 : any_weight) : weight[g.edge_count_predicate[k]];
      const double w_vu = is_any ? (named[u] ? 0.0 : any_weight) : weight[g.edge_count_predicate[k]];
      if (w_uv == 0 && w_vu == 0) continue;
      const double all = static_cast<double>(g.edge_count_value[k]);
      const double forward = directed ? static_cast<double>(g.edge_count_forward[k]) : all;
      const double backward = directed ? all - forward : all;
      if (forward > 0 && w_uv > 0) s[u][v] += w_uv * forward;
      if (backward > 0 && w_vu > 0) s[v][u] += w_vu * backward;
    }
  }
  inherit_from_kinds(g, named, kind_weight, s);
  return s;
}

}  // namespace

bool is_support_predicate(const std::string& name) {
  const auto list = dataset::default_support_predicates();
  return std::find(list.begin(), list.end(), name) != list.end();
}

SupportLists support_lists(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                           const SupportTargetOptions& opt) {
  const Strengths strengths = support_strengths(g, edge_ids, opt.any_weight, opt.kind_weight);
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
