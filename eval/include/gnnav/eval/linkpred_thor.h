#pragma once
// `gnnav eval linkpred-thor`: how well a model trained on Visual Genome alone predicts which
// object categories are next to each other in the real AI2-THOR floorplans (thor_links.h),
// beside two baselines on the same VG graph: the graph itself ("VG count > 3") and the
// classic heuristics. No THOR data reaches training or calibration.
//
// Methods (each scores every unordered pair of evaluated categories):
//   gnn           the model over the VG graph's training edges (its calibration was fitted
//                 with exactly those message edges, on the VG validation split)
//   gnn_all_edges the same over every VG edge (validation and test edges as well)
//   gnn_isolated  the model with no edges at all: each category from its own features, the
//                 way the runtime sees a target it has not placed yet
//   vg_count      linked when the VG graph has the edge (some relationship counted > 3 times);
//                 AUC from the largest count
//   common_neighbours, adamic_adar, katz   over the VG training edges, Platt-calibrated on the
//                 VG validation split as the trainer does
// Metrics: accuracy at p >= 0.5, balanced accuracy (mean of the true-positive and
// true-negative rates), ROC-AUC, and accuracy on a balanced sample (every linked pair and as
// many unlinked ones drawn at random, the paper's setting), over all pairs and per room type.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/dataset/cooccurrence_graph.h"
#include "gnnav/eval/linkpred_report.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {

struct LinkPredThorOptions {
  uint64_t seed = 0;  // the balanced samples
  bool katz = true;   // Katz needs a sparse Cholesky factorisation; cheap at this size
};

struct MethodResult {
  std::string name, description;
  PairMetrics all;
  std::map<std::string, PairMetrics> per_room;
};

struct LinkPredThorReport {
  std::vector<std::string> categories;         // THOR types evaluated
  std::vector<std::string> dropped;            // structure types left out
  std::vector<std::string> unmapped;           // types with no model category (left out)
  std::vector<std::string> not_in_graph;       // evaluated types whose category the VG graph lacks
  std::vector<runtime::LabelMapping> mapping;  // per evaluated type, how it mapped
  std::vector<MethodResult> methods;           // gnn first
  int scenes = 0;
  LinkPredThorOptions options;
  const MethodResult* find(const std::string& name) const;
  LinkPredThorSummary summary() const;  // methods.front()
};

// `vg` is the co-occurrence graph the model was trained on (its stored link split gives the
// training edges and the validation pairs). Throws gnnav::Error if nothing maps.
LinkPredThorReport evaluate_linkpred_thor(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper,
                                          const std::vector<sim::ThorScene>& scenes, const sim::ThorLinkTruth& truth,
                                          const dataset::CooccurrenceGraph& vg,
                                          const LinkPredThorOptions& options = {});

std::string linkpred_thor_json(const LinkPredThorReport& report);
std::string linkpred_thor_markdown(const LinkPredThorReport& report);

}  // namespace gnnav::eval
