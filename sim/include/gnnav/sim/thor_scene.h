#pragma once
// An AI2-THOR floorplan as the evaluation and `gnnav search` need it: every object's type,
// centre, axis-aligned box, receptacle relations and flags, from the scene metadata files
// (../shared/data/thor/scenes/FloorPlanN.json: event.metadata["objects"] keyed by objectId).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace gnnav::sim {

struct ThorObject {
  std::string id, type;                                // "CounterTop|-00.08|+01.15|00.00", "CounterTop"
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // centre, metres (x right, y up, z forward)
  Eigen::Vector3f box_center = Eigen::Vector3f::Zero(), box_size = Eigen::Vector3f::Zero();  // axis-aligned
  std::vector<std::string> parents;                                                          // parentReceptacles (ids)
  bool receptacle = false, pickupable = false, moveable = false, openable = false, is_open = false;
  bool toggleable = false, is_toggled = false, sliceable = false, cookable = false, dirtyable = false, is_dirty = false;
  int parent = -1;  // index of the first parent in ThorScene::objects, or -1
};

struct ThorScene {
  std::string name;                       // "FloorPlan1"
  std::vector<ThorObject> objects;        // sorted by id
  int find(const std::string& id) const;  // index or -1
};

// Throws gnnav::Error naming the file and the byte offset on malformed input.
ThorScene load_thor_scene(const std::filesystem::path& path);

}  // namespace gnnav::sim
