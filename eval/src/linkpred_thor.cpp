#include "gnnav/eval/linkpred_thor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>

#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/random.h"
#include "gnnav/models/message_graph.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/scoring/heuristics.h"
#include "gnnav/scoring/metrics.h"
#include "gnnav/scoring/platt.h"

namespace gnnav::eval {
namespace {

using Pairs = std::vector<std::array<int32_t, 2>>;

// One method's scores over the evaluated pairs: a probability (thresholded at 0.5) and a score
// for the AUC (any monotone transform of the evidence).
struct Scored {
  std::vector<double> probability, score;
};

PairMetrics metrics_on(const Scored& s, const std::vector<float>& y, const std::vector<size_t>& subset, uint64_t seed) {
  PairMetrics m;
  std::vector<double> p, sc;
  std::vector<float> yy;
  std::vector<size_t> pos, neg;
  for (size_t i : subset) {
    p.push_back(s.probability[i]);
    sc.push_back(s.score[i]);
    yy.push_back(y[i]);
    (y[i] > 0.5f ? pos : neg).push_back(i);
  }
  m.pairs = static_cast<int64_t>(subset.size());
  m.linked = static_cast<int64_t>(pos.size());
  if (subset.empty()) return m;
  m.accuracy = scoring::accuracy_at_half(p, yy);
  if (!pos.empty() && !neg.empty()) m.auc = scoring::roc_auc(sc, yy);
  double tp = 0, tn = 0;
  for (size_t i : pos) tp += s.probability[i] >= 0.5;
  for (size_t i : neg) tn += s.probability[i] < 0.5;
  const double tpr = pos.empty() ? 0 : tp / static_cast<double>(pos.size());
  const double tnr = neg.empty() ? 0 : tn / static_cast<double>(neg.size());
  m.balanced_accuracy = (tpr + tnr) / 2;
  // The balanced sample: every linked pair and as many unlinked ones, drawn without
  // replacement (a seeded partial Fisher-Yates shuffle), or all of them if fewer.
  Rng rng(seed);
  const size_t take = std::min(pos.size(), neg.size());
  for (size_t i = 0; i < take; ++i) std::swap(neg[i], neg[i + rng.below(neg.size() - i)]);
  double right = 0;
  for (size_t i : pos) right += s.probability[i] >= 0.5;
  for (size_t i = 0; i < take; ++i) right += s.probability[neg[i]] < 0.5;
  m.accuracy_balanced_sample = right / static_cast<double>(pos.size() + take);
  return m;
}

// Every unordered pair of evaluated types (indices into the report's categories), its label over
// all floorplans, and per room type the pairs whose types are both present there (with the label
// there).
struct LabelledPairs {
  Pairs pairs;
  std::vector<float> y;
  std::vector<size_t> everything;
  std::map<std::string, std::vector<size_t>> room_subset;
  std::map<std::string, std::vector<float>> room_y;
};

// How each evaluated type reaches the model and the VG graph: its index in the link truth, its
// model category and its graph node (-1: not in the graph).
struct EvaluatedTypes {
  std::vector<int32_t> truth_index, model_cat, graph_node;
};

// THOR types -> model categories -> VG graph nodes (the graph's names are the model's).
EvaluatedTypes map_thor_types(const runtime::LabelMapper& mapper, const sim::ThorLinkTruth& truth,
                              const dataset::CooccurrenceGraph& vg, LinkPredThorReport& r) {
  EvaluatedTypes types;
  for (size_t t = 0; t < truth.categories.size(); ++t) {
    const auto m = mapper.map(truth.categories[t]);
    if (m.category < 0) {
      r.unmapped.push_back(truth.categories[t]);
      continue;
    }
    const auto g = vg.find_category(m.category_name);
    if (!g) r.not_in_graph.push_back(truth.categories[t]);
    r.categories.push_back(truth.categories[t]);
    r.mapping.push_back(m);
    types.truth_index.push_back(static_cast<int32_t>(t));
    types.model_cat.push_back(m.category);
    types.graph_node.push_back(g ? static_cast<int32_t>(*g) : -1);
  }
  if (r.categories.size() < 2)
    throw Error("eval linkpred-thor: fewer than two AI2-THOR types map onto the model's vocabulary");
  return types;
}

LabelledPairs label_pairs(const sim::ThorLinkTruth& truth, const std::vector<int32_t>& truth_index) {
  LabelledPairs l;
  const size_t n = truth_index.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b) {
      l.pairs.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)});
      l.y.push_back(truth.is_linked(truth_index[a], truth_index[b]) ? 1.0f : 0.0f);
    }
  for (const auto& room : sim::room_types()) {
    const auto it = truth.present.find(room);
    if (it == truth.present.end()) continue;
    std::vector<char> here(truth.categories.size(), 0);
    for (int32_t c : it->second) here[static_cast<size_t>(c)] = 1;
    auto& ys = l.room_y[room];
    ys.assign(l.pairs.size(), 0.0f);
    for (size_t i = 0; i < l.pairs.size(); ++i) {
      const int32_t ta = truth_index[static_cast<size_t>(l.pairs[i][0])],
                    tb = truth_index[static_cast<size_t>(l.pairs[i][1])];
      if (!here[static_cast<size_t>(ta)] || !here[static_cast<size_t>(tb)]) continue;
      l.room_subset[room].push_back(i);
      ys[i] = truth.is_linked_in(room, ta, tb) ? 1.0f : 0.0f;
    }
  }
  l.everything.resize(l.pairs.size());
  std::iota(l.everything.begin(), l.everything.end(), size_t{0});
  return l;
}

// Scores one method over all pairs and per room type, and appends it to the report.
void add_method(LinkPredThorReport& r, const LabelledPairs& l, const std::string& name, const std::string& description,
                const Scored& s) {
  MethodResult m;
  m.name = name;
  m.description = description;
  m.all = metrics_on(s, l.y, l.everything, r.options.seed);
  for (const auto& [room, subset] : l.room_subset)
    m.per_room[room] = metrics_on(s, l.room_y.at(room), subset, r.options.seed);
  r.methods.push_back(std::move(m));
}

// VG graph edges (the given ones) as edges between model categories; edges with an end the
// model lacks are left out.
std::vector<std::array<uint32_t, 2>> model_edges(const runtime::RuntimeModel& model,
                                                 const dataset::CooccurrenceGraph& vg,
                                                 const std::vector<std::array<uint32_t, 2>>& graph_edges) {
  std::vector<std::array<uint32_t, 2>> out;
  for (const auto& [ga, gb] : graph_edges) {
    const auto a = model.category(vg.categories[ga]), b = model.category(vg.categories[gb]);
    if (a && b) out.push_back({static_cast<uint32_t>(*a), static_cast<uint32_t>(*b)});
  }
  return out;
}

std::vector<std::array<uint32_t, 2>> vg_train_edges(const dataset::CooccurrenceGraph& vg) {
  std::vector<std::array<uint32_t, 2>> out;
  for (uint32_t e : vg.split.train_edges) out.push_back(vg.edges[e]);
  return out;
}

// The model's calibrated probability and logit for each pair, with `edges` as its message graph.
Scored model_pair_scores(const runtime::RuntimeModel& model, const Pairs& model_pairs,
                         const std::vector<std::array<uint32_t, 2>>& edges) {
  const auto& file = model.file();
  const int32_t vocab = static_cast<int32_t>(file.vocabulary.size());
  const auto mg = models::MessageGraph::from_undirected(vocab, edges, file.params.config.self_loops);
  Scored s;
  s.score = models::vocabulary_pair_logits(file.params, file.node_features, mg, model_pairs);
  for (double z : s.score) s.probability.push_back(file.calibration.probability(z));
  return s;
}

// The model over the VG training edges, over every VG edge and over none (nodes are the model's
// vocabulary), and the always-no reference.
void add_model_methods(LinkPredThorReport& r, const LabelledPairs& l, const EvaluatedTypes& types,
                       const runtime::RuntimeModel& model, const dataset::CooccurrenceGraph& vg) {
  Pairs model_pairs;
  for (const auto& [a, b] : l.pairs)
    model_pairs.push_back({types.model_cat[static_cast<size_t>(a)], types.model_cat[static_cast<size_t>(b)]});
  add_method(r, l, "gnn", "GAT over the VG graph's training edges (the model's calibration)",
             model_pair_scores(model, model_pairs, model_edges(model, vg, vg_train_edges(vg))));
  add_method(r, l, "gnn_all_edges", "GAT over every VG edge (validation and test edges too; still no THOR data)",
             model_pair_scores(model, model_pairs, model_edges(model, vg, vg.edges)));
  add_method(r, l, "gnn_isolated", "GAT with no edges: each category from its own features",
             model_pair_scores(model, model_pairs, {}));
  // The reference any accuracy over all pairs has to beat: most type pairs are never linked.
  Scored s;
  s.probability.assign(l.pairs.size(), 0.0);
  s.score.assign(l.pairs.size(), 0.0);
  add_method(r, l, "always_no", "says no link for every pair (accuracy = the share of unlinked pairs; AUC 0.5)", s);
}

// The evaluated pairs as VG graph node pairs; `in_graph` is false where a type is not in the graph
// (or both are the same node), and such a pair scores 0.
struct GraphPairs {
  Pairs pairs;
  std::vector<char> in_graph;
};

GraphPairs graph_pairs_of(const LabelledPairs& l, const EvaluatedTypes& types) {
  GraphPairs g;
  for (const auto& [a, b] : l.pairs) {
    const int32_t ga = types.graph_node[static_cast<size_t>(a)], gb = types.graph_node[static_cast<size_t>(b)];
    g.in_graph.push_back(ga >= 0 && gb >= 0 && ga != gb);
    g.pairs.push_back({std::max(ga, 0), std::max(gb, 0)});
  }
  return g;
}

// The VG graph directly: linked when it has the edge, scored by the edge's largest count.
Scored vg_count_scores(const dataset::CooccurrenceGraph& vg, const GraphPairs& g) {
  Scored s;
  for (size_t i = 0; i < g.pairs.size(); ++i) {
    const auto e = g.in_graph[i]
                       ? vg.find_edge(static_cast<uint32_t>(g.pairs[i][0]), static_cast<uint32_t>(g.pairs[i][1]))
                       : std::nullopt;
    s.probability.push_back(e ? 1.0 : 0.0);
    s.score.push_back(e ? static_cast<double>(vg.edge_max(*e)) : 0.0);
  }
  return s;
}

// The VG validation split (its edges, then its negatives): what the heuristics are calibrated on.
struct ValidationPairs {
  Pairs pairs;
  std::vector<float> y;
};

ValidationPairs vg_validation_pairs(const dataset::CooccurrenceGraph& vg) {
  ValidationPairs v;
  for (uint32_t e : vg.split.val_edges)
    v.pairs.push_back({static_cast<int32_t>(vg.edges[e][0]), static_cast<int32_t>(vg.edges[e][1])}), v.y.push_back(1);
  for (const auto& [a, b] : vg.split.val_negatives)
    v.pairs.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)}), v.y.push_back(0);
  return v;
}

// A heuristic's raw score per graph pair (0 off the graph), Platt-calibrated on the validation
// split as the trainer does.
template <class ScoreOf>
Scored calibrated_heuristic_scores(const ValidationPairs& val, const GraphPairs& g, ScoreOf&& score_of) {
  const auto cal = scoring::fit_platt(score_of(val.pairs), val.y).calibration;
  const std::vector<double> raw = score_of(g.pairs);
  Scored s;
  for (size_t i = 0; i < g.pairs.size(); ++i) {
    s.score.push_back(g.in_graph[i] ? raw[i] : 0.0);
    s.probability.push_back(cal.probability(s.score.back()));
  }
  return s;
}

// Katz's damping, chosen on the VG validation AUC as the trainer does.
double katz_damping(const scoring::HeuristicScorer& h, const ValidationPairs& val) {
  double best = 0.5, best_auc = -1;
  for (double f : {0.05, 0.2, 0.5, 0.8}) {
    const double a = scoring::roc_auc(h.katz(val.pairs, f), val.y);
    if (a > best_auc) best_auc = a, best = f;
  }
  return best;
}

// The VG graph itself, and the classic heuristics on its training edges.
void add_graph_methods(LinkPredThorReport& r, const LabelledPairs& l, const EvaluatedTypes& types,
                       const dataset::CooccurrenceGraph& vg) {
  const GraphPairs g = graph_pairs_of(l, types);
  add_method(r, l, "vg_count", "linked when some VG relationship between the two was counted more than 3 times",
             vg_count_scores(vg, g));
  const scoring::HeuristicScorer h(static_cast<int32_t>(vg.num_nodes()), vg_train_edges(vg));
  const ValidationPairs val = vg_validation_pairs(vg);
  if (val.pairs.empty()) return;
  add_method(r, l, "common_neighbours", "common neighbours on the VG training edges",
             calibrated_heuristic_scores(val, g, [&](const Pairs& p) { return h.common_neighbours(p); }));
  add_method(r, l, "adamic_adar", "Adamic-Adar on the VG training edges",
             calibrated_heuristic_scores(val, g, [&](const Pairs& p) { return h.adamic_adar(p); }));
  if (!r.options.katz) return;
  const double damping = katz_damping(h, val);
  add_method(r, l, "katz", "Katz index on the VG training edges",
             calibrated_heuristic_scores(val, g, [&](const Pairs& p) { return h.katz(p, damping); }));
}

}  // namespace

const MethodResult* LinkPredThorReport::find(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

LinkPredThorReport evaluate_linkpred_thor(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                                          const std::vector<sim::ThorScene>& scenes, const sim::ThorLinkTruth& truth,
                                          const dataset::CooccurrenceGraph& vg, const LinkPredThorOptions& options) {
  LinkPredThorReport r;
  r.options = options;
  r.scenes = static_cast<int>(scenes.size());
  r.dropped = truth.dropped;
  const EvaluatedTypes types = map_thor_types(mapper, truth, vg, r);
  const LabelledPairs l = label_pairs(truth, types.truth_index);
  add_model_methods(r, l, types, model, vg);
  add_graph_methods(r, l, types, vg);
  return r;
}

LinkPredThorSummary LinkPredThorReport::summary() const { return {methods.front().name, methods.front().all}; }

namespace {

void metrics_json(JsonWriter& j, const PairMetrics& m) {
  j.begin_object();
  m.write_fields(j);
  j.end_object();
}

void per_room_json(JsonWriter& j, const std::map<std::string, PairMetrics>& per_room) {
  j.key("per_room_type").begin_object();
  for (const auto& [room, m] : per_room) {
    j.key(room);
    metrics_json(j, m);
  }
  j.end_object();
}

void strings(JsonWriter& j, const std::string& key, const std::vector<std::string>& v) {
  j.key(key).begin_array();
  for (const auto& s : v) j.value(s);
  j.end_array();
}

}  // namespace

std::string linkpred_thor_json(const LinkPredThorReport& r) {
  JsonWriter j;
  j.begin_object();
  r.summary().to_json(j);
  per_room_json(j, r.methods.front().per_room);
  j.key("methods").begin_object();
  for (const auto& m : r.methods) {
    j.key(m.name).begin_object().field("description", m.description).key("all");
    metrics_json(j, m.all);
    per_room_json(j, m.per_room);
    j.end_object();
  }
  j.end_object();
  strings(j, "categories", r.categories);
  strings(j, "dropped_structure", r.dropped);
  strings(j, "unmapped", r.unmapped);
  strings(j, "not_in_vg_graph", r.not_in_graph);
  j.key("mapping").begin_object();
  for (const auto& m : r.mapping)
    j.key(m.label)
        .begin_object()
        .field("category", m.category_name)
        .field("how", runtime::mapping_name(m.how))
        .end_object();
  j.end_object();
  j.field("scenes", r.scenes).field("seed", r.options.seed).field("distance_m", 1.0);
  j.end_object();
  return j.str() + "\n";
}

std::string linkpred_thor_markdown(const LinkPredThorReport& r) {
  std::string out;
  char line[512];
  auto pct = [](double v) { return 100.0 * v; };
  out += "# Zero-shot link prediction on AI2-THOR\n\n";
  std::snprintf(line, sizeof line,
                "%d floorplans, %zu object types (%zu pairs, %lld linked); structure dropped: ", r.scenes,
                r.categories.size(), static_cast<size_t>(r.methods.front().all.pairs),
                static_cast<long long>(r.methods.front().all.linked));
  out += line;
  for (size_t i = 0; i < r.dropped.size(); ++i) out += (i ? ", " : "") + r.dropped[i];
  out += r.unmapped.empty() ? "; every type maps onto the model.\n\n" : "; not in the model: ";
  for (size_t i = 0; i < r.unmapped.size(); ++i)
    out += (i ? ", " : "") + r.unmapped[i] + (i + 1 == r.unmapped.size() ? ".\n\n" : "");
  out +=
      "Accuracy is over all pairs, next to `always_no` (every pair unlinked) and the paper's 67.36%; balanced accuracy "
      "is the mean of the\n"
      "rates on linked and unlinked pairs, which always-no cannot game.\n\n";
  out +=
      "| method | accuracy | balanced accuracy | AUC | accuracy, balanced sample |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& m : r.methods) {
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.3f | %.2f |\n", m.name.c_str(), pct(m.all.accuracy),
                  pct(m.all.balanced_accuracy), m.all.auc, pct(m.all.accuracy_balanced_sample));
    out += line;
  }
  out += "\nAccuracy on a balanced sample (%), per room type (the paper: 67.36 over all):\n\n| method |";
  for (const auto& room : sim::room_types()) out += " " + room + " |";
  out += "\n| --- |";
  for (size_t i = 0; i < sim::room_types().size(); ++i) out += " --- |";
  out += "\n";
  for (const auto& m : r.methods) {
    out += "| " + m.name + " |";
    for (const auto& room : sim::room_types()) {
      const auto it = m.per_room.find(room);
      std::snprintf(line, sizeof line, " %.2f |",
                    it == m.per_room.end() ? 0.0 : pct(it->second.accuracy_balanced_sample));
      out += line;
    }
    out += "\n";
  }
  out += "\nMethods:\n";
  for (const auto& m : r.methods) out += "- `" + m.name + "`: " + m.description + "\n";
  return out;
}

}  // namespace gnnav::eval
