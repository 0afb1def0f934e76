#include "gnnav/sim/floorplans.h"

#include <charconv>

#include "gnnav/common/error.h"

namespace gnnav::sim {
namespace fs = std::filesystem;

std::vector<int> floorplan_range(const std::string& range) {
  const auto bad = [&] {
    return Error("floorplans \"" + range + "\": expected LO-HI with 1 <= LO <= HI <= 30 (e.g. 21-30)");
  };
  const size_t dash = range.find('-');
  if (dash == std::string::npos) throw bad();
  int lo = 0, hi = 0;
  const char* b = range.data();
  const auto r1 = std::from_chars(b, b + dash, lo);
  const auto r2 = std::from_chars(b + dash + 1, b + range.size(), hi);
  if (r1.ec != std::errc() || r1.ptr != b + dash || r2.ec != std::errc() || r2.ptr != b + range.size()) throw bad();
  if (lo < 1 || hi > 30 || lo > hi) throw bad();
  std::vector<int> out;
  for (int base : {0, 200, 300, 400})
    for (int n = lo; n <= hi; ++n) out.push_back(base + n);
  return out;
}

EpisodeSet parse_episode_set(const std::string& set) {
  EpisodeSet s;
  if (set.rfind("cos", 0) == 0)
    s.cos_targets = true;
  else if (set.rfind("all", 0) == 0)
    s.cos_targets = false;
  else
    throw Error("episode set \"" + set + "\": expected cos or all and a floorplan range (cos21-30, cos1-20, all1-30)");
  s.floorplans = floorplan_range(set.substr(3));
  return s;
}

ThorScene load_floorplan(const fs::path& data, int number) {
  return load_thor_scene(data / "scenes" / ("FloorPlan" + std::to_string(number) + ".json"));
}

std::vector<ThorScene> load_floorplans(const fs::path& data, const std::vector<int>& numbers) {
  std::vector<ThorScene> out;
  for (int n : numbers) out.push_back(load_floorplan(data, n));
  return out;
}

fs::path reachable_for_scene(const fs::path& scene) {
  return scene.parent_path().parent_path() / "reachable" / scene.filename();
}

std::vector<ThorScene> load_training_floorplans(const fs::path& data) {
  return load_floorplans(data, floorplan_range("1-20"));
}

}  // namespace gnnav::sim
