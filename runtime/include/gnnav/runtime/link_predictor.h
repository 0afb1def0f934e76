#pragma once
// Where is the target likely to be? A GAT forward pass over the scene graph with the target as
// one more node (joined to nothing: the model has to say where it belongs) gives, for every
// candidate object, the calibrated probability that the target is next to it, and the
// neighbours whose attention weighed most in that object's last-layer embedding.
#include <vector>

#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/scene_graph.h"

namespace gnnav::runtime {

struct Ranked {
  int object = -1;            // scene object id
  double probability = 0;     // calibrated P(target next to the object)
  double logit = 0;
  std::vector<std::pair<int, double>> because;  // (neighbour object id, attention weight), strongest first
};

class LinkPredictor {
 public:
  explicit LinkPredictor(const RuntimeModel& model) : model_(&model) {}
  // Scores `candidates` (scene object ids) for `target_category`, best first. Objects whose
  // category is -1 take no part in the graph. Throws gnnav::Error for an unknown category.
  std::vector<Ranked> rank(const SceneGraph& scene, int32_t target_category, const std::vector<int>& candidates) const;

 private:
  const RuntimeModel* model_;  // not owned; a pointer so sessions can be reassigned
};

}  // namespace gnnav::runtime
