#pragma once
// Which AI2-THOR floorplans an evaluation runs on, and the protocol around them: anything chosen
// or tuned is chosen on floorplans 1-20 of each room type; floorplans 21-30 are the test set,
// run once for each reported figure (docs/eval.md).
#include <filesystem>
#include <string>
#include <vector>

#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

// "LO-HI" (1 <= LO <= HI <= 30): floorplans LO..HI of each room type, kitchens first
// (n, 200 + n, 300 + n, 400 + n). Throws gnnav::Error naming the text otherwise.
std::vector<int> floorplan_range(const std::string& range);

// An episode set of `gnnav eval search`: "cos" (COS-POMDP's three target classes per room type)
// or "all" (every pickupable type present), then a range: cos21-30, cos1-20, all1-30, ...
struct EpisodeSet {
  bool cos_targets = true;
  std::vector<int> floorplans;
};
EpisodeSet parse_episode_set(const std::string& set);

// data is ../shared/data/thor. Throws gnnav::Error naming the file.
ThorScene load_floorplan(const std::filesystem::path& data, int number);
std::vector<ThorScene> load_floorplans(const std::filesystem::path& data, const std::vector<int>& numbers);
// The reachable grid that goes with a scene file in the AI2-THOR data layout:
// DIR/scenes/NAME.json -> DIR/reachable/NAME.json.
std::filesystem::path reachable_for_scene(const std::filesystem::path& scene);

// The in-domain scenes (floorplans 1-20 of each room type), for what is estimated from scenes.
std::vector<ThorScene> load_training_floorplans(const std::filesystem::path& data);

}  // namespace gnnav::sim
