#include "gnnav/runtime/scene_graph.h"

#include <algorithm>
#include <cstring>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"

namespace gnnav::runtime {
namespace {

template <class T>
uint64_t hash_bytes(const T& value, uint64_t h) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  return fnv1a64(std::string_view(bytes, sizeof(T)), h);
}

// What an object contributes to the encoding: its category, its position (the joins) and its
// receptacle. Labels and keys do not reach the model.
uint64_t fingerprint_after(uint64_t h, const SceneObject& o) {
  h = hash_bytes(o.category, h);
  for (int k = 0; k < 3; ++k) h = hash_bytes(o.position[k], h);
  return hash_bytes(o.parent, h);
}

}  // namespace

uint64_t SceneGraph::initial_fingerprint(const SceneGraphOptions& options) {
  return hash_bytes(options.edge_distance_m, fnv1a64("gnnav scene graph"));
}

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
  prefix_.push_back(fingerprint_after(prefix_.back(), object));
  objects_.push_back(std::move(object));
  return id;
}

void SceneGraph::reserve(int objects, int edges) {
  objects_.reserve(static_cast<size_t>(std::max(objects, 0)));
  edges_.reserve(static_cast<size_t>(std::max(edges, 0)));
  prefix_.reserve(static_cast<size_t>(std::max(objects, 0)) + 1);
}

}  // namespace gnnav::runtime
