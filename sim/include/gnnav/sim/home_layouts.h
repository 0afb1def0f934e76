#pragma once
// Days in one home: the layouts `gnnav eval memory` searches, one per day.
//
// Day 0 is the floorplan as AI2-THOR has it. Each later day starts from the day before and
// places the pickupable objects again: each one, with probability `move_probability`, is moved
// to another receptacle of its home, drawn with the weight of how often its type rests on that
// receptacle's type in floorplans 1-20 of the room type (spread evenly over that type's
// instances; the one it is on is excluded); otherwise it stays. A type seen on no other
// receptacle of the home stays. Furniture never moves. A moved object lands at a uniformly
// random point of the receptacle's top (inside it, on its floor, for an openable one, where a
// closed door hides it), and whatever it holds moves with it. The generator is seeded and the
// same everywhere for a seed (gnnav::Rng).
//
// A layout directory in the scene format can be read instead (FloorPlanN_epK.json, K = 0..days-1),
// so that real rearrangement data can be used.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

// Room type -> pickupable type -> receptacle type -> how many instances rest there.
using SeenOn = std::map<std::string, std::map<std::string, std::map<std::string, double>>>;
// Counted over the given scenes (floorplans 1-20): every non-Floor, non-pickupable parent receptacle.
SeenOn seen_on(const std::vector<ThorScene>& scenes);

struct LayoutOptions {
  double move_probability = 0.3;  // per object per day
  uint64_t seed = 0;
};

// The next day's layout of `today` (the header's rule), `day` mixing into the seed.
ThorScene next_layout(const ThorScene& today, const SeenOn& seen, int day, const LayoutOptions& options);
// Days 0..days-1 of a home; day 0 is `home` itself.
std::vector<ThorScene> make_layouts(const ThorScene& home, const SeenOn& seen, int days, const LayoutOptions& options);

// A scene in the AI2-THOR scene format (the fields load_thor_scene reads), for --write-layouts.
std::string thor_scene_json(const ThorScene& scene);
// DIR/NAME_epK.json for K = 0..days-1, each named `name` once loaded. Throws gnnav::Error naming
// a missing or malformed file.
std::vector<ThorScene> load_layouts(const std::filesystem::path& dir, const std::string& name, int days);

}  // namespace gnnav::sim
