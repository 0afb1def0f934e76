#pragma once
// Ground truth for zero-shot link prediction on AI2-THOR: which object categories are "next to"
// each other in the real floorplans. Two categories are linked when, in some floorplan, an
// instance of one is within `distance_m` of an instance of the other (object centres) or is in
// or on it (parentReceptacles). Computed over all floorplans and per room type.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

// AI2-THOR's floorplan numbering: 1-30 kitchens, 201-230 living rooms, 301-330 bedrooms,
// 401-430 bathrooms. Returns "kitchen", "living_room", "bedroom", "bathroom", or "" for other
// names. `name` is "FloorPlanN" (a "_physics" suffix is allowed).
std::string room_type_of(const std::string& floorplan);
const std::vector<std::string>& room_types();  // the four, in the paper's order
// A room type as a home's map names the room: "living_room" -> "living room".
std::string room_name(const std::string& room_type);

struct ThorLinkOptions {
  double distance_m = 1.0;
  // Categories that are only structure, dropped before counting (the scenes list the floor as
  // an object; walls and ceilings are not objects in the metadata).
  std::vector<std::string> structure = {"Floor"};
};

struct ThorLinkTruth {
  std::vector<std::string> categories;  // object types present, sorted, structure dropped
  std::vector<std::string> dropped;     // structure types that were present
  // Unordered pairs (a < b, indices into categories) of distinct categories that are linked.
  std::vector<std::array<int32_t, 2>> linked;
  // Per room type: the categories present there, and the linked pairs seen there.
  std::map<std::string, std::vector<int32_t>> present;
  std::map<std::string, std::vector<std::array<int32_t, 2>>> linked_in;
  int scenes = 0;
  bool is_linked(int32_t a, int32_t b) const;  // over all floorplans
  bool is_linked_in(const std::string& room, int32_t a, int32_t b) const;
};

ThorLinkTruth thor_link_truth(const std::vector<ThorScene>& scenes, const ThorLinkOptions& options = {});

}  // namespace gnnav::sim
