#pragma once
// What the robot knows about the room: the stationary objects it was given (furniture,
// fixtures) and whatever it has detected since, each with a position and the model category it
// maps to. Two objects are joined when they are closer than Options::edge_distance_m or one is
// the other's receptacle; the GAT passes messages along those joins.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/models/message_graph.h"

namespace gnnav::runtime {

struct Box3 {
  Eigen::Vector3f min, max;
};

struct SceneObject {
  std::string label;                                   // as the detector or the map says it
  int32_t category = -1;                               // model vocabulary index; -1 when it does not map
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // metres, world frame
  std::optional<Box3> box;
  bool stationary = false;  // furniture and fixtures: the places the robot searches
  int parent = -1;          // id of the receptacle it is in or on, or -1
  std::string key;          // the map's name for this instance, stable across days (home_memory.h); may be empty
};

struct SceneGraphOptions {
  float edge_distance_m = 1.0f;  // join objects whose centres are closer than this
};

class SceneGraph {
 public:
  explicit SceneGraph(SceneGraphOptions options = {}) : options_(options) {}
  // Adds an object and returns its id (ids are dense, in insertion order). Joins it to every
  // object within the edge distance and to its parent.
  int add(SceneObject object);
  // Room for this many objects and joins without reallocating (a search session reserves
  // ahead so its query loop allocates nothing).
  void reserve(int objects, int edges);
  const SceneObject& object(int id) const { return objects_.at(static_cast<size_t>(id)); }
  int size() const { return static_cast<int>(objects_.size()); }
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  const SceneGraphOptions& options() const { return options_; }

 private:
  SceneGraphOptions options_;
  std::vector<SceneObject> objects_;
  std::vector<std::array<int, 2>> edges_;  // (a, b), a < b
};

}  // namespace gnnav::runtime
