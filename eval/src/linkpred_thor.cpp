#include "gnnav/eval/linkpred_thor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/random.h"
#include "gnnav/models/message_graph.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/train/heuristics.h"
#include "gnnav/train/metrics.h"
#include "gnnav/train/platt.h"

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
  m.accuracy = train::accuracy_at_half(p, yy);
  if (!pos.empty() && !neg.empty()) m.auc = train::roc_auc(sc, yy);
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

}  // namespace

const MethodResult* LinkPredThorReport::find(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return &m;
  return nullptr;
}

LinkPredThorReport evaluate_linkpred_thor(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                                          const std::vector<ThorScene>& scenes, const ThorLinkTruth& truth,
                                          const dataset::CooccurrenceGraph& vg, const LinkPredThorOptions& options) {
  LinkPredThorReport r;
  r.options = options;
  r.scenes = static_cast<int>(scenes.size());
  r.dropped = truth.dropped;
  // THOR types -> model categories -> VG graph nodes (the graph's names are the model's).
  std::vector<int32_t> truth_index, model_cat, graph_node;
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
    truth_index.push_back(static_cast<int32_t>(t));
    model_cat.push_back(m.category);
    graph_node.push_back(g ? static_cast<int32_t>(*g) : -1);
  }
  if (r.categories.size() < 2)
    throw Error("eval linkpred-thor: fewer than two AI2-THOR types map onto the model's vocabulary");

  // Every unordered pair of evaluated types, its label over all floorplans, and the room types
  // where both are present (with the label there).
  const size_t n = r.categories.size();
  Pairs pairs;  // indices into r.categories
  std::vector<float> y;
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b) {
      pairs.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)});
      y.push_back(truth.is_linked(truth_index[a], truth_index[b]) ? 1.0f : 0.0f);
    }
  std::map<std::string, std::vector<size_t>> room_subset;
  std::map<std::string, std::vector<float>> room_y;
  for (const auto& room : room_types()) {
    const auto it = truth.present.find(room);
    if (it == truth.present.end()) continue;
    std::vector<char> here(truth.categories.size(), 0);
    for (int32_t c : it->second) here[static_cast<size_t>(c)] = 1;
    auto& ys = room_y[room];
    ys.assign(pairs.size(), 0.0f);
    for (size_t i = 0; i < pairs.size(); ++i) {
      const int32_t ta = truth_index[static_cast<size_t>(pairs[i][0])],
                    tb = truth_index[static_cast<size_t>(pairs[i][1])];
      if (!here[static_cast<size_t>(ta)] || !here[static_cast<size_t>(tb)]) continue;
      room_subset[room].push_back(i);
      ys[i] = truth.is_linked_in(room, ta, tb) ? 1.0f : 0.0f;
    }
  }
  std::vector<size_t> everything(pairs.size());
  std::iota(everything.begin(), everything.end(), size_t{0});

  auto add_method = [&](const std::string& name, const std::string& description, const Scored& s) {
    MethodResult m;
    m.name = name;
    m.description = description;
    m.all = metrics_on(s, y, everything, options.seed);
    for (const auto& [room, subset] : room_subset) m.per_room[room] = metrics_on(s, room_y[room], subset, options.seed);
    r.methods.push_back(std::move(m));
  };

  // The model, over the VG training edges and over none. Nodes are the model's vocabulary.
  const auto& file = model.file();
  const int32_t vocab = static_cast<int32_t>(file.vocabulary.size());
  std::vector<std::array<uint32_t, 2>> train_edges;
  for (uint32_t e : vg.split.train_edges) {
    const auto a = model.category(vg.categories[vg.edges[e][0]]), b = model.category(vg.categories[vg.edges[e][1]]);
    if (a && b) train_edges.push_back({static_cast<uint32_t>(*a), static_cast<uint32_t>(*b)});
  }
  Pairs model_pairs;
  for (const auto& [a, b] : pairs)
    model_pairs.push_back({model_cat[static_cast<size_t>(a)], model_cat[static_cast<size_t>(b)]});
  auto model_scores = [&](const std::vector<std::array<uint32_t, 2>>& edges) {
    const auto mg = models::MessageGraph::from_undirected(vocab, edges, file.params.config.self_loops);
    Scored s;
    s.score = models::vocabulary_pair_logits(file.params, file.node_features, mg, model_pairs);
    for (double z : s.score) s.probability.push_back(file.calibration.probability(z));
    return s;
  };
  add_method("gnn", "GAT over the VG graph's training edges (the model's calibration)", model_scores(train_edges));
  std::vector<std::array<uint32_t, 2>> all_edges;
  for (const auto& [ga, gb] : vg.edges) {
    const auto a = model.category(vg.categories[ga]), b = model.category(vg.categories[gb]);
    if (a && b) all_edges.push_back({static_cast<uint32_t>(*a), static_cast<uint32_t>(*b)});
  }
  add_method("gnn_all_edges", "GAT over every VG edge (validation and test edges too; still no THOR data)",
             model_scores(all_edges));
  add_method("gnn_isolated", "GAT with no edges: each category from its own features", model_scores({}));
  {
    // The reference any accuracy over all pairs has to beat: most type pairs are never linked.
    Scored s;
    s.probability.assign(pairs.size(), 0.0);
    s.score.assign(pairs.size(), 0.0);
    add_method("always_no", "says no link for every pair (accuracy = the share of unlinked pairs; AUC 0.5)", s);
  }

  // The VG graph directly, and the heuristics on its training edges.
  Pairs graph_pairs;
  std::vector<char> in_graph;
  for (const auto& [a, b] : pairs) {
    const int32_t ga = graph_node[static_cast<size_t>(a)], gb = graph_node[static_cast<size_t>(b)];
    in_graph.push_back(ga >= 0 && gb >= 0 && ga != gb);
    graph_pairs.push_back({std::max(ga, 0), std::max(gb, 0)});
  }
  {
    Scored s;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const auto e =
          in_graph[i] ? vg.find_edge(static_cast<uint32_t>(graph_pairs[i][0]), static_cast<uint32_t>(graph_pairs[i][1]))
                      : std::nullopt;
      s.probability.push_back(e ? 1.0 : 0.0);
      s.score.push_back(e ? static_cast<double>(vg.edge_max(*e)) : 0.0);
    }
    add_method("vg_count", "linked when some VG relationship between the two was counted more than 3 times", s);
  }
  std::vector<std::array<uint32_t, 2>> vg_train;
  for (uint32_t e : vg.split.train_edges) vg_train.push_back(vg.edges[e]);
  const train::HeuristicScorer h(static_cast<int32_t>(vg.num_nodes()), vg_train);
  Pairs val_pairs;
  std::vector<float> val_y;
  for (uint32_t e : vg.split.val_edges)
    val_pairs.push_back({static_cast<int32_t>(vg.edges[e][0]), static_cast<int32_t>(vg.edges[e][1])}),
        val_y.push_back(1);
  for (const auto& [a, b] : vg.split.val_negatives)
    val_pairs.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)}), val_y.push_back(0);
  auto heuristic = [&](const std::string& name, const std::string& description, auto&& score_of) {
    const auto cal = train::fit_platt(score_of(val_pairs), val_y).calibration;
    const std::vector<double> raw = score_of(graph_pairs);
    Scored s;
    for (size_t i = 0; i < pairs.size(); ++i) {
      s.score.push_back(in_graph[i] ? raw[i] : 0.0);
      s.probability.push_back(cal.probability(s.score.back()));
    }
    add_method(name, description, s);
  };
  if (!val_pairs.empty()) {
    heuristic("common_neighbours", "common neighbours on the VG training edges",
              [&](const Pairs& p) { return h.common_neighbours(p); });
    heuristic("adamic_adar", "Adamic-Adar on the VG training edges", [&](const Pairs& p) { return h.adamic_adar(p); });
    if (options.katz) {
      // Damping chosen on the VG validation AUC, as the trainer does.
      double best = 0.5, best_auc = -1;
      for (double f : {0.05, 0.2, 0.5, 0.8}) {
        const double a = train::roc_auc(h.katz(val_pairs, f), val_y);
        if (a > best_auc) best_auc = a, best = f;
      }
      heuristic("katz", "Katz index on the VG training edges", [&](const Pairs& p) { return h.katz(p, best); });
    }
  }
  return r;
}

namespace {

void metrics_json(JsonWriter& j, const PairMetrics& m) {
  j.begin_object()
      .field("accuracy", m.accuracy)
      .field("balanced_accuracy", m.balanced_accuracy)
      .field("auc", m.auc)
      .field("accuracy_balanced_sample", m.accuracy_balanced_sample)
      .field("pairs", m.pairs)
      .field("linked", m.linked)
      .end_object();
}

void strings(JsonWriter& j, const std::string& key, const std::vector<std::string>& v) {
  j.key(key).begin_array();
  for (const auto& s : v) j.value(s);
  j.end_array();
}

}  // namespace

std::string linkpred_thor_json(const LinkPredThorReport& r) {
  JsonWriter j;
  const MethodResult& gnn = r.methods.front();
  j.begin_object();
  j.field("method", gnn.name);
  j.field("accuracy", gnn.all.accuracy).field("balanced_accuracy", gnn.all.balanced_accuracy).field("auc", gnn.all.auc);
  j.field("accuracy_balanced_sample", gnn.all.accuracy_balanced_sample)
      .field("pairs", gnn.all.pairs)
      .field("linked", gnn.all.linked);
  j.key("per_room_type").begin_object();
  for (const auto& [room, m] : gnn.per_room) {
    j.key(room);
    metrics_json(j, m);
  }
  j.end_object();
  j.key("methods").begin_object();
  for (const auto& m : r.methods) {
    j.key(m.name).begin_object().field("description", m.description).key("all");
    metrics_json(j, m.all);
    j.key("per_room_type").begin_object();
    for (const auto& [room, pm] : m.per_room) {
      j.key(room);
      metrics_json(j, pm);
    }
    j.end_object().end_object();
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
  for (const auto& room : room_types()) out += " " + room + " |";
  out += "\n| --- |";
  for (size_t i = 0; i < room_types().size(); ++i) out += " --- |";
  out += "\n";
  for (const auto& m : r.methods) {
    out += "| " + m.name + " |";
    for (const auto& room : room_types()) {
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
