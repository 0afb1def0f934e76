#include "gnnav/runtime/scene_graph.h"

#include <algorithm>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

int SceneGraph::add(SceneObject object) {
  if (!object.position.allFinite()) throw Error("scene graph: object '" + object.label + "' has a non-finite position");
  const int id = size();
  if (object.parent >= id)
    throw Error("scene graph: object '" + object.label + "' names a receptacle that is not in the scene");
  const float r2 = options_.edge_distance_m * options_.edge_distance_m;
  for (int j = 0; j < id; ++j) {
    const SceneObject& o = objects_[static_cast<size_t>(j)];
    if ((o.position - object.position).squaredNorm() < r2 || object.parent == j || o.parent == id)
      edges_.push_back({j, id});
  }
  objects_.push_back(std::move(object));
  return id;
}

void SceneGraph::reserve(int objects, int edges) {
  objects_.reserve(static_cast<size_t>(std::max(objects, 0)));
  edges_.reserve(static_cast<size_t>(std::max(edges, 0)));
}

}  // namespace gnnav::runtime
