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
  std::string room;         // the room of a home it stands in ("kitchen"), as the map names it; may be empty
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
  // A fingerprint of the first n objects (0 <= n <= size()) and the options: what the joins
  // among them and a GAT encoding of them depend on (categories, positions, receptacles). Two
  // scenes with the same fingerprint at n hold the same first n objects and joins, so a cached
  // encoding of one is a prefix of the other's (LinkPredictor keeps encodings between queries).
  uint64_t fingerprint(int n) const { return prefix_.at(static_cast<size_t>(n)); }
  uint64_t fingerprint() const { return prefix_.back(); }

 private:
  SceneGraphOptions options_;
  std::vector<SceneObject> objects_;
  std::vector<std::array<int, 2>> edges_;                           // (a, b), a < b, in the order they were made
  std::vector<uint64_t> prefix_ = {initial_fingerprint(options_)};  // fingerprint(n) for n = 0..size()
  static uint64_t initial_fingerprint(const SceneGraphOptions& options);
};

}  // namespace gnnav::runtime
