#include "gnnav/train/support_targets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gnnav/common/random.h"
#include "gnnav/dataset/predicates.h"
#include "gnnav/names/named_holder.h"
#include "gnnav/names/vocabulary_match.h"

namespace gnnav::train {
namespace {

using Strengths = std::vector<std::map<uint32_t, double>>;  // per subject: object -> S

// The id of the pair tables' predicate-less "(any)" in the graph, or UINT32_MAX without one.
uint32_t any_predicate(const dataset::CooccurrenceGraph& g) {
  const auto it = std::find(g.predicates.begin(), g.predicates.end(), "(any)");
  return it == g.predicates.end() ? UINT32_MAX : static_cast<uint32_t>(it - g.predicates.begin());
}

// Per category, whether some count on any edge names it: with a predicate (by_pair_table
// false) or the pair table's predicate-less "(any)" (true). A category only a pair table names
// (AI2-THOR's "towel holder", "stove burner") has no other support evidence.
std::vector<char> named_on_some_edge(const dataset::CooccurrenceGraph& g, bool by_pair_table) {
  const uint32_t any = any_predicate(g);
  std::vector<char> named(g.num_nodes(), 0);
  for (uint32_t e = 0; e < g.num_edges(); ++e)
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k)
      if ((g.edge_count_predicate[k] == any) == by_pair_table) named[g.edges[e][0]] = named[g.edges[e][1]] = 1;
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
  const uint32_t any = any_predicate(g);
  for (size_t p = 0; p < g.predicates.size(); ++p) weight[p] = is_support_predicate(g.predicates[p]) ? 1.0 : 0.0;
  const std::vector<char> named = named_on_some_edge(g, false);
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

// The predicate-less "(any)" counts of the given edges, both directions summed per pair, and
// per category those with it as the object (A_in).
struct AnyCounts {
  Strengths pair;
  std::vector<double> total, in;
};

AnyCounts any_counts(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids) {
  AnyCounts a{Strengths(g.num_nodes()), std::vector<double>(g.num_nodes(), 0.0),
              std::vector<double>(g.num_nodes(), 0.0)};
  const uint32_t any = any_predicate(g);
  if (any == UINT32_MAX) return a;
  const bool directed = g.edge_count_forward.size() == g.edge_count_value.size();
  for (uint32_t e : edge_ids)
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k) {
      if (g.edge_count_predicate[k] != any) continue;
      const auto [u, v] = g.edges[e];
      const double all = static_cast<double>(g.edge_count_value[k]);
      const double forward = directed ? static_cast<double>(g.edge_count_forward[k]) : all / 2;  // u -> v
      a.pair[u][v] += all, a.pair[v][u] += all;
      a.total[u] += all, a.total[v] += all;
      a.in[v] += forward, a.in[u] += all - forward;
    }
  return a;
}

// S made symmetric, and its sums per category: the pair evidence of a subject the pair table
// never names.
AnyCounts symmetric_support(const Strengths& s) {
  AnyCounts a{Strengths(s.size()), std::vector<double>(s.size(), 0.0), {}};
  for (uint32_t t = 0; t < s.size(); ++t)
    for (const auto& [f, v] : s[t]) a.pair[t][f] += v, a.pair[f][t] += v, a.total[t] += v, a.total[f] += v;
  return a;
}

// H(f): what rests on f by the support predicates; for an object no predicate names, the larger
// of its kind's share and the pair table's relationships into it, on the support counts' scale.
std::vector<double> holder_strengths(const dataset::CooccurrenceGraph& g, const Strengths& s, const AnyCounts& any,
                                     const SupportTargetOptions& opt) {
  const std::vector<char> named = named_on_some_edge(g, false);
  std::vector<double> h(g.num_nodes(), 0.0);
  for (const auto& row : s)
    for (const auto& [f, v] : row) h[f] += v;
  double h_both = 0, in_both = 0;  // ρ's sums
  for (uint32_t f = 0; f < g.num_nodes(); ++f)
    if (named[f] && any.in[f] > 0) h_both += h[f], in_both += any.in[f];
  const double rho = in_both > 0 ? h_both / in_both : 0.0;
  const std::vector<int32_t> proxy = kind_proxies(g, named);
  std::vector<double> out = h;
  for (uint32_t f = 0; f < g.num_nodes(); ++f)
    if (!named[f])
      out[f] = std::max(proxy[f] >= 0 ? opt.kind_weight * h[static_cast<size_t>(proxy[f])] : 0.0,
                        opt.holder_fill * rho * any.in[f]);
  return out;
}

// The candidates of subject t's list: every other category, or (a large graph) those with
// evidence and sampled negatives; only `allowed` ones when given.
std::set<uint32_t> list_candidates(uint32_t t, uint32_t n, const std::map<uint32_t, double>& positives,
                                   const SupportTargetOptions& opt, Rng& rng,
                                   const std::vector<char>* allowed = nullptr) {
  std::set<uint32_t> candidates;
  if (n <= opt.all_candidates_up_to) {
    for (uint32_t f = 0; f < n; ++f)
      if (f != t && (allowed == nullptr || (*allowed)[f])) candidates.insert(f);
    return candidates;
  }
  for (const auto& [f, v] : positives)
    if (allowed == nullptr || (*allowed)[f]) candidates.insert(f);
  for (uint32_t i = 0; i < opt.negatives; ++i)
    if (const auto f = static_cast<uint32_t>(rng.below(n)); f != t && (allowed == nullptr || (*allowed)[f]))
      candidates.insert(f);
  return candidates;
}

void add_list(SupportLists& out, uint32_t t, const std::set<uint32_t>& candidates, const std::vector<double>& q,
              double total) {
  size_t i = 0;
  for (uint32_t f : candidates) {
    out.targets.push_back(static_cast<int32_t>(t));
    out.candidates.push_back(static_cast<int32_t>(f));
    out.lists.q.push_back(static_cast<float>(q[i++]));
  }
  out.lists.begin.push_back(static_cast<int32_t>(out.targets.size()));
  out.lists.weight.push_back(static_cast<float>(std::log1p(total)));
  out.subjects.push_back(static_cast<int32_t>(t));
}

SupportLists count_lists(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                         const SupportTargetOptions& opt) {
  const Strengths strengths = support_strengths(g, edge_ids, opt.any_weight, opt.kind_weight);
  Rng rng(opt.seed);
  SupportLists out;
  out.lists.begin.push_back(0);
  for (uint32_t t = 0; t < g.num_nodes(); ++t) {
    double total = 0;
    for (const auto& [f, s] : strengths[t]) total += s;
    if (total < opt.min_total) continue;
    const std::set<uint32_t> candidates = list_candidates(t, g.num_nodes(), strengths[t], opt, rng);
    std::vector<double> q;
    for (uint32_t f : candidates) {
      const auto it = strengths[t].find(f);
      q.push_back(it == strengths[t].end() ? 0.0 : it->second / total);
    }
    add_list(out, t, candidates, q, total);
  }
  return out;
}

// Per target, the categories whose names say they hold it (names/named_holder.h: the towel
// holder for the towel), each with its lift over the best other candidate: named_weight for an
// exact name, its square root for the target's kind alone (a towel holder for a hand towel); none when
// the recipe does not weigh names.
using NamedLifts = std::vector<std::map<uint32_t, double>>;

NamedLifts named_holders(const dataset::CooccurrenceGraph& g, const SupportTargetOptions& opt) {
  NamedLifts out(g.num_nodes());
  if (opt.named_weight <= 0) return out;
  const names::NameNormalizer normalizer(nullptr, names::NameNormalizerOptions{});
  for (const auto& p : names::NamedHolder(normalizer).pairs(g.categories))
    out[p.target][static_cast<uint32_t>(p.holder)] =
        p.match == names::NamedHolder::Match::kExact ? std::log(opt.named_weight) : 0.5 * std::log(opt.named_weight);
  return out;
}

// A holder named for the target weighs at least its lift times the best other candidate
// (log-scores q, in the candidates' order).
void lift_named_holders(const std::set<uint32_t>& candidates, const std::map<uint32_t, double>& lifts,
                        std::vector<double>& q) {
  if (lifts.empty()) return;
  double best = -HUGE_VAL;
  size_t i = 0;
  for (auto f = candidates.begin(); f != candidates.end(); ++f, ++i)
    if (!lifts.count(*f)) best = std::max(best, q[i]);
  i = 0;
  for (auto f = candidates.begin(); f != candidates.end(); ++f, ++i)
    if (const auto it = lifts.find(*f); it != lifts.end()) q[i] = std::max(q[i], best + it->second);
}

SupportLists holder_affinity_lists(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                                   const SupportTargetOptions& opt) {
  const Strengths support = support_strengths(g, edge_ids, 0.0, 0.0);
  const AnyCounts any = any_counts(g, edge_ids), sym = symmetric_support(support);
  const std::vector<double> holds = holder_strengths(g, support, any, opt);
  const NamedLifts named = named_holders(g, opt);
  // The candidates: the categories the pair table names and those no relationship names (the
  // robot's own labels, GraphBuildOptions::extra_category_files): the things of a home. VG's
  // sky and buildings hold the most of all, and a head that had to rank them would spend itself
  // on them. Without a pair table, every category. Named on any edge: a class whose only pairs
  // were held out for testing (the towel holder's one edge) is still one of the home's things;
  // only its counts stay unseen.
  const std::vector<char> in_table = named_on_some_edge(g, true);
  std::vector<char> indoor(g.num_nodes(), 0);
  bool any_table = false;
  for (uint32_t f = 0; f < g.num_nodes(); ++f) {
    indoor[f] = in_table[f] || g.degree(f) == 0;
    any_table = any_table || in_table[f];
  }
  Rng rng(opt.seed);
  SupportLists out;
  out.lists.begin.push_back(0);
  for (uint32_t t = 0; t < g.num_nodes(); ++t) {
    const AnyCounts& e = any.total[t] > 0 ? any : sym;  // the pair table where it names t
    if (e.total[t] < opt.min_total) continue;
    const std::set<uint32_t> candidates =
        list_candidates(t, g.num_nodes(), e.pair[t], opt, rng, any_table ? &indoor : nullptr);
    std::vector<double> q;
    for (uint32_t f : candidates) {
      const auto it = e.pair[t].find(f);
      const double pair = (it == e.pair[t].end() ? 0.0 : it->second) + 0.5;
      q.push_back(opt.holder_power * std::log(holds[f] + 1) +
                  opt.affinity_weight * (std::log(pair) - opt.affinity_norm * std::log(e.total[f] + 1)));
    }
    lift_named_holders(candidates, named[t], q);
    const double top = *std::max_element(q.begin(), q.end());
    double z = 0;
    for (double& v : q) z += (v = std::exp(v - top));
    for (double& v : q) v /= z;
    add_list(out, t, candidates, q, e.total[t]);
  }
  return out;
}

}  // namespace

bool is_support_predicate(const std::string& name) {
  const auto list = dataset::default_support_predicates();
  return std::find(list.begin(), list.end(), name) != list.end();
}

SupportLists support_lists(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& edge_ids,
                           const SupportTargetOptions& opt) {
  return opt.recipe == SupportTargetOptions::Recipe::kHolderAffinity ? holder_affinity_lists(g, edge_ids, opt)
                                                                     : count_lists(g, edge_ids, opt);
}

}  // namespace gnnav::train
