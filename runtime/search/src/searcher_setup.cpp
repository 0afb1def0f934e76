#include "gnnav/runtime/searcher_setup.h"

#include <cmath>
#include <functional>

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

struct Knob {
  const char* name;
  const char* help;
  bool whole;  // an integer (or a 0/1 flag)
  std::function<double&(SearcherOptions&)> real;
  std::function<int&(SearcherOptions&)> integer;
  std::function<bool&(SearcherOptions&)> flag;
};

// The one list of names; SearcherOptions (searcher.h) documents each.
const std::vector<Knob>& knobs() {
  static const std::vector<Knob> k = {
      {"max_steps", "the budget in primitive actions, Done included", true, nullptr,
       [](SearcherOptions& o) -> int& { return o.max_steps; }, nullptr},
      {"look_cost", "actions a look at an area costs beyond the drive there", false,
       [](SearcherOptions& o) -> double& { return o.look_cost; }, nullptr, nullptr},
      {"prior_weight", "how much the prior's shares count against the drive (0: nearest first)", false,
       [](SearcherOptions& o) -> double& { return o.prior_weight; }, nullptr, nullptr},
      {"surface_weight", "an area's share also grows as (its points)^this", false,
       [](SearcherOptions& o) -> double& { return o.surface_weight; }, nullptr, nullptr},
      {"weigh_drive", "1: trade the shares against the drive; 0: by share alone (an ablation)", true, nullptr, nullptr,
       [](SearcherOptions& o) -> bool& { return o.weigh_drive; }},
      {"success_distance_m", "Done needs the target in view at most this far", false,
       [](SearcherOptions& o) -> double& { return o.success_distance_m; }, nullptr, nullptr},
      {"confirm_probability", "P(target at the sighting) before Done", false,
       [](SearcherOptions& o) -> double& { return o.confirm_probability; }, nullptr, nullptr},
      {"final_probability", "the same on the budget's last action", false,
       [](SearcherOptions& o) -> double& { return o.final_probability; }, nullptr, nullptr},
      {"same_place_m", "detections this close are one sighting", false,
       [](SearcherOptions& o) -> double& { return o.same_place_m; }, nullptr, nullptr},
      {"memory_sightings", "frames that must see the target at one spot before the memory keeps the find", true,
       nullptr, [](SearcherOptions& o) -> int& { return o.memory_sightings; }, nullptr},
      {"camera_height_m", "boxes rising through this height block sight", false,
       [](SearcherOptions& o) -> double& { return o.map.camera_height_m; }, nullptr, nullptr},
      {"fov_deg", "the camera's horizontal field of view", false,
       [](SearcherOptions& o) -> double& { return o.map.fov_deg; }, nullptr, nullptr},
      {"view_margin_m", "viewpoints up to the detector's range plus this", false,
       [](SearcherOptions& o) -> double& { return o.map.view_margin_m; }, nullptr, nullptr},
      {"max_surface_points", "points sampled per area", true, nullptr,
       [](SearcherOptions& o) -> int& { return o.map.max_surface_points; }, nullptr},
  };
  return k;
}

double read(const Knob& k, SearcherOptions& o) {
  if (k.real) return k.real(o);
  if (k.integer) return k.integer(o);
  return k.flag(o) ? 1 : 0;
}

}  // namespace

std::vector<SearcherOptionInfo> searcher_option_table(const SearcherOptions& options) {
  SearcherOptions o = options;
  std::vector<SearcherOptionInfo> out;
  for (const Knob& k : knobs()) out.push_back({k.name, k.help, read(k, o)});
  return out;
}

void set_searcher_option(SearcherOptions& options, std::string_view name, double value) {
  const Knob* knob = nullptr;
  std::string names;
  for (const Knob& k : knobs()) {
    if (k.name == name) knob = &k;
    names += (names.empty() ? "" : ", ") + std::string(k.name);
  }
  if (knob == nullptr)
    throw Error("searcher option \"" + std::string(name) + "\": unknown (expected one of " + names + ")");
  if (!std::isfinite(value) || (knob->whole && (value != std::floor(value) || std::abs(value) > 1e9)))
    throw Error("searcher option \"" + std::string(name) + "\": expected " +
                (knob->whole ? "a whole number" : "a finite number"));
  if (knob->flag && value != 0 && value != 1)
    throw Error("searcher option \"" + std::string(name) + "\": expected 0 or 1");
  SearcherOptions o = options;
  if (knob->real) knob->real(o) = value;
  if (knob->integer) knob->integer(o) = static_cast<int>(value);
  if (knob->flag) knob->flag(o) = value != 0;
  o.validate();  // names the option out of its range
  options = o;
}

std::vector<KnownObject> known_objects_of(const SceneGraph& scene) {
  std::vector<KnownObject> out;
  for (int i = 0; i < scene.size(); ++i) {
    const SceneObject& o = scene.object(i);
    out.push_back({o.label, o.category, o.position, o.box, o.key, o.parent, o.room});
  }
  return out;
}

std::unique_ptr<Searcher> make_model_searcher(const RuntimeModel& model, std::shared_ptr<const SearchMap> map,
                                              int32_t target_category, std::string target_label,
                                              const SearcherOptions& options, const RoomPrior* rooms) {
  if (!map) throw Error("searcher: no map given");
  auto prior = std::make_unique<ModelPrior>(model, map->known(), target_category, true);
  if (rooms) prior->use_rooms(*rooms, target_label);
  return std::make_unique<Searcher>(std::move(map), std::move(prior), target_category, std::move(target_label),
                                    options);
}

}  // namespace gnnav::runtime
