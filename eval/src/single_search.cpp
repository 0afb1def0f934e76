#include "gnnav/eval/single_search.h"

#include <optional>

#include "gnnav/common/error.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/home_world.h"
#include "gnnav/sim/known_map.h"
#include "gnnav/sim/thor_scene.h"

namespace gnnav::eval {
namespace {

std::unique_ptr<sim::SearchWorld> load_single_world(const SingleSearchOptions& o) {
  if (o.home > 0) {
    auto world = std::make_unique<sim::SearchWorld>(sim::make_home_world(sim::load_home(o.data, o.home)));
    if (world->objects_of_type(o.target).empty())
      throw Error(world->scene().name + ": no object of type " + o.target + " in this home");
    return world;
  }
  const std::string reachable = o.reachable.empty() ? sim::reachable_for_scene(o.scene).string() : o.reachable;
  if (!std::filesystem::exists(reachable))
    throw Error(reachable +
                ": no reachable grid there (the AI2-THOR layout puts it in ../reachable beside scenes/; or give "
                "--reachable)");
  auto world =
      std::make_unique<sim::SearchWorld>(sim::load_thor_scene(o.scene), runtime::load_thor_reachable(reachable));
  if (world->objects_of_type(o.target).empty())
    throw Error(o.scene + ": no object of type " + o.target + " in this floorplan");
  return world;
}

bool any_visible(const sim::SearchWorld& world, const std::string& target) {
  for (int o : world.objects_of_type(target))
    if (!world.hidden(o)) return true;
  return false;
}

}  // namespace

SingleSearch run_single_search(const SingleSearchOptions& o, const runtime::RuntimeModel& model,
                               const runtime::LabelMapper& mapper) {
  SingleSearch s;
  s.world = load_single_world(o);
  const sim::SearchWorld& world = *s.world;
  s.target = mapper.map(o.target);
  if (s.target.category < 0)
    throw Error("gnnav search: the target \"" + o.target + "\" does not map onto the model's vocabulary");
  sim::CategoryOf categories;
  for (const auto& obj : world.scene().objects)
    if (!categories.count(obj.type)) categories[obj.type] = mapper.map(obj.type).category;
  s.target_visible = any_visible(world, o.target);
  const auto episode = sim::draw_episode(world, 0, o.target, o.seed, false);
  if (!episode) throw Error(world.scene().name + ": no free cell to start from");
  s.episode = *episode;

  const bool ideal = o.detector_profile.empty();
  const runtime::DetectorProfile profile =
      ideal ? runtime::DetectorProfile() : runtime::DetectorProfile::load(o.detector_profile);
  // A noisy detector's false positives: of the target's class, and of every class the profile has for the room.
  sim::DetectorSimulator detector(world, profile, ideal,
                                  ideal ? std::vector<std::string>{} : std::vector<std::string>{o.target});
  if (ideal) detector.set_ideal_range(o.ideal_range_m);
  runtime::DetectorRates rates = sim::told_rates(profile, world.room_type(), o.target, ideal);
  if (ideal) rates.range_m = o.ideal_range_m;

  PriorInputs in;
  in.world = &world;
  in.target = o.target;
  in.categories = &categories;
  in.seed = s.episode.seed;
  in.start = s.episode.start.cell;
  in.model = &model;
  std::optional<models::WordVectors> vectors;
  std::optional<runtime::RoomPrior> rooms;
  if (o.home > 0 && !o.room_vectors.empty()) {
    vectors = models::WordVectors::load(o.room_vectors);
    in.rooms = &rooms.emplace(*vectors, model.vocabulary(), o.rooms);
  }
  s.agent = make_searcher_agent("gnn", in, o.searcher, rates);
  s.agent->keep_trace(o.keep_trace);
  s.result = sim::run_episode(world, s.episode, *s.agent, detector, o.searcher.max_steps);
  return s;
}

}  // namespace gnnav::eval
