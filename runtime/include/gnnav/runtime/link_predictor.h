#pragma once
// Where is the target likely to be? A GAT forward pass over the scene graph with the target as
// one more node (joined to nothing: the model has to say where it belongs) gives, for every
// candidate object, the calibrated probability that the target is next to it, and the
// neighbours whose attention weighed most in that object's last-layer embedding. A model with
// a graded support head also gives each candidate's share of where the target rests, and the
// ranking follows that share: a link probability near 1 for every linked candidate says that
// they are related, not which comes first.
//
// The query loop allocates nothing once warm: the parameters are bound once, the first GAT
// layer's projection is computed once per category (models::encode_projected), and the graph,
// the pairs and every intermediate matrix are padded to capacities that only grow, so repeated
// queries on a growing scene write into the same memory. Padding nodes are isolated and padding
// pairs are dropped, so they change no result. The last layer passes messages only into the
// nodes that are scored (models::encode_projected's `last` graph).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "gnnav/models/gat_model.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/scene_graph.h"

namespace gnnav::runtime {

struct Neighbour {
  int object = -1;    // scene object id
  double weight = 0;  // attention weight (mean over heads) of its message
};

// The strongest few neighbours, strongest first, in fixed storage (a ranking allocates nothing).
struct Explanation {
  static constexpr int kMax = 3;
  std::array<Neighbour, kMax> items{};
  int count = 0;
  const Neighbour* begin() const { return items.data(); }
  const Neighbour* end() const { return items.data() + count; }
  size_t size() const { return static_cast<size_t>(count); }
  bool empty() const { return count == 0; }
  const Neighbour& operator[](size_t i) const { return items[i]; }
  // Keeps n if it is among the kMax strongest so far.
  void offer(Neighbour n);
};

struct Ranked {
  int object = -1;         // scene object id
  double probability = 0;  // calibrated P(target next to the object), the link predictor's
  double logit = 0;
  // With a support head (models::ModelConfig::support_hidden): P(the target rests at this
  // object | it rests at one of the candidates), a softmax over the candidates; rankings order
  // by it. Without one, equal to `probability`.
  double share = 0;
  Explanation because;  // the neighbours that weighed most
  // With a home's memory (SearchSession::use_memory): where the target was last found at this
  // object, so the robot can look at that spot rather than at the whole piece of furniture.
  std::optional<Eigen::Vector3f> remembered;
};

class LinkPredictor {
 public:
  explicit LinkPredictor(const RuntimeModel& model);
  // Scores `candidates` (scene object ids) for `target_category` into `out`, best first (ties
  // go to the lower object id). Objects whose category is -1 take no part in the graph.
  // Throws gnnav::Error for an unknown category or a candidate outside the scene.
  void rank(const SceneGraph& scene, int32_t target_category, const std::vector<int>& candidates,
            std::vector<Ranked>& out);
  std::vector<Ranked> rank(const SceneGraph& scene, int32_t target_category, const std::vector<int>& candidates);
  const RuntimeModel& model() const { return *model_; }

 private:
  // The steps of rank(), in order; each fills part of the per-query workspace below.
  struct ForwardVars {
    int logits = -1;   // ctx_ slot of [pair capacity, 1]
    int support = -1;  // ctx_ slot of the support logits; -1 without a support head
  };
  void check_query(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) const;
  int32_t place_nodes(const SceneGraph& scene, int32_t target);  // returns the target's node
  void choose_pairs(int32_t target_node, const std::vector<int>& candidates);
  void join_nodes(const SceneGraph& scene, int32_t real_nodes);
  ForwardVars forward(const SceneGraph& scene, int32_t target, int32_t real_nodes);
  int support_logits(const SceneGraph& scene, int32_t target);
  void collect_ranking(const ForwardVars& vars, std::vector<Ranked>& out);

  const RuntimeModel* model_;  // not owned; a pointer so sessions can be reassigned
  models::PlainContext<float> ctx_;
  models::ParameterVars<int> params_;
  int projection_ = -1;  // slot of [vocabulary, H0*F0]: each category's first-layer projection
  int alone_ = -1;       // slot of [vocabulary, out]: each category encoded alone (support head only)
  size_t mark_ = 0;      // ctx_ slots up to here (parameters, projection) survive a query
  // Per-query workspace, kept for its memory.
  std::vector<int> node_of_, object_of_, scored_;
  std::vector<int32_t> categories_, support_targets_, support_candidates_;
  std::vector<char> read_;  // per node: its last-layer embedding is read (candidate, target)
  std::vector<std::array<int32_t, 2>> directed_, directed_last_, pairs_;
  models::MessageGraph graph_, graph_last_;  // all joins; the last layer's (into read nodes)
  int32_t node_capacity_ = 0, edge_capacity_ = 0, last_edge_capacity_ = 0, pair_capacity_ = 0;
};

}  // namespace gnnav::runtime
