#pragma once
// Where is the target likely to be? A GAT forward pass over the scene graph with the target as
// one more node (joined to nothing: the model has to say where it belongs) gives, for every
// candidate object, the calibrated probability that the target is next to it, and the
// neighbours whose attention weighed most in that object's last-layer embedding. A model with
// a graded support head also gives each candidate's share of where the target rests, and the
// ranking follows that share: a link probability near 1 for every linked candidate says that
// they are related, not which comes first.
//
// A query encodes again only what changed since the last one (scene_encoder.h): the nodes near
// what was added, through the layers. Scores are kept per candidate for the target too, and
// computed again only for candidates whose embedding changed. A session's first query starts
// from the home's known objects, encoded once (keep_known). The query loop allocates nothing
// once warm: every pass runs in a context of its size class that keeps its matrices.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "gnnav/models/gat_model.h"
#include "gnnav/runtime/context_pool.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/scene_encoder.h"
#include "gnnav/runtime/scene_graph.h"

namespace gnnav::runtime {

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
  // Encodes `scene` whole and keeps it: the first query of every later search whose scene
  // starts with these objects (the same home's known furniture) encodes only what was added.
  void keep_known(const SceneGraph& scene);
  const RuntimeModel& model() const { return *model_; }

 private:
  void check_query(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) const;
  void score_candidates(int32_t target, const std::vector<int>& candidates);
  void score_nodes(int32_t target);
  void score_support(int32_t target);
  template <class RowOf>
  int fill_rows(ContextPool::Context& c, int32_t target, const std::vector<int>& items, RowOf&& row_of);
  void sort_ranking();
  void collect_ranking(std::vector<Ranked>& out);

  const RuntimeModel* model_;  // not owned; a pointer so sessions can be reassigned
  // The model's shared tables: each category's projection (the encoder's input) and each
  // encoded alone [vocabulary, out] (the target's embedding). Before encoder_, which reads them.
  std::shared_ptr<const RuntimeModel::CategoryTables> tables_;
  SceneEncoder encoder_;
  ContextPool scoring_;
  // Per node, the link scores for scored_target_ from the embedding of version `version`: for
  // the latest encoding, and for the kept one of the known objects (so a new search in the
  // same home scores again only what its own detections changed).
  struct Scores {
    std::vector<uint64_t> version;
    std::vector<float> logit;
    std::vector<double> probability;
    bool holds(size_t node, uint64_t v) const { return node < version.size() && version[node] == v; }
    void copy(size_t node, const Scores& from);
    void grow(size_t nodes);
  };
  int32_t scored_target_ = -1;
  Scores latest_scores_, known_scores_;
  // The support logit of (scored_target_, category), per category (it reads categories alone, so
  // candidates of one category share it exactly, and their ties stay ties); NaN: not yet.
  std::vector<float> support_;
  // Per-query workspace, kept for its memory.
  std::vector<char> read_;
  std::vector<int> scored_, todo_;  // the query's scored objects; the nodes to score again
  struct RankKey {
    double share;
    int object;
  };
  std::vector<RankKey> order_, next_order_;  // the ranking (the last query's until sort_ranking)
  std::vector<int> slot_;                    // per scene object: its index in scored_, or -1
  std::vector<char> placed_;                 // per index of scored_: in next_order_ already
  std::vector<int32_t> support_targets_, support_candidates_, categories_;
  std::vector<double> shares_;
  std::vector<std::array<int32_t, 2>> pairs_;
};

}  // namespace gnnav::runtime
