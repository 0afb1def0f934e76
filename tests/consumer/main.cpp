// Loads a model with the installed runtime and ranks two pieces of furniture (the core alone);
// built with every component (GNNAV_CONSUMER_ALL), it also uses each of them once.
#include <cstdio>

#include "gnnav/runtime/link_predictor.h"
#include "gnnav/runtime/runtime_model.h"
#ifdef GNNAV_CONSUMER_ALL
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/household.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/localization.h"
#include "gnnav/runtime/map_io.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/runtime/pddl.h"
#include "gnnav/runtime/robot_description.h"
#include "gnnav/runtime/searcher_setup.h"
#endif

namespace {

#ifdef GNNAV_CONSUMER_ALL
// One call into each component; false (with a message) if one misbehaves.
bool use_components(const gnnav::runtime::RuntimeModel& model) {
  using namespace gnnav::runtime;
  const auto fused = fuse_observations({{1, 2, 3}, {1.02, 2, 3}}, {});                // localization
  const auto mapped = LabelMapper(model, nullptr).map(model.vocabulary()[0]);         // labels
  const auto grid = from_reachable_positions({{0, 0}, {0.25, 0}, {0.5, 0}}, 0.25);    // planning
  const auto domain = pddl::parse_domain(household_domain_pddl(), "household.pddl");  // tasks
  bool robot_refused = false;                                                         // robot
  try {
    parse_robot_description("<robot name='r'/>", "<inline>");
  } catch (const std::exception&) {
    robot_refused = true;
  }
  bool map_refused = false;  // maps
  try {
    load_ros_map("/no/such/map.yaml");
  } catch (const std::exception&) {
    map_refused = true;
  }
  // search: the searcher the robot runs, one frame in a 3-cell corridor with one table
  const KnownObject table{
      model.vocabulary()[0], 0, {0.5f, 0.4f, 0.f}, Box3{{0.4f, 0.f, -0.1f}, {0.6f, 0.8f, 0.1f}}, "t", -1};
  auto map = std::make_shared<const SearchMap>(grid, std::vector<KnownObject>{table}, DetectorProfile::kDefault);
  auto searcher = make_model_searcher(model, map, 1, model.vocabulary()[1]);
  const SearchDecision d = searcher->step({grid.world_to_cell(0, 0), 0}, {});
  std::printf("components: fused x=%.2f, mapped %d, grid %dx%d, domain %zu actions, searcher %s\n", fused.position.x(),
              mapped.category, grid.width(), grid.height(), domain.actions.size(), phase_name(d.phase));
  return mapped.category == 0 && grid.width() > 0 && !domain.actions.empty() && robot_refused && map_refused &&
         d.phase == SearchPhase::kSearching && d.action.has_value();
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const auto model = gnnav::runtime::RuntimeModel::load(argv[1]);
    gnnav::runtime::SceneGraph scene;
    for (int i = 0; i < 2; ++i) {
      gnnav::runtime::SceneObject o;
      o.label = model.vocabulary()[static_cast<size_t>(i)];
      o.category = i;
      o.position = {static_cast<float>(3 * i), 0.f, 0.f};
      o.stationary = true;
      scene.add(o);
    }
    const auto ranked = gnnav::runtime::LinkPredictor(model).rank(scene, 2, {0, 1});
    std::printf("ranked %zu, best %s p=%.3f\n", ranked.size(), scene.object(ranked[0].object).label.c_str(),
                ranked[0].probability);
    bool ok = ranked.size() == 2 && ranked[0].probability >= ranked[1].probability;
#ifdef GNNAV_CONSUMER_ALL
    ok = use_components(model) && ok;
#endif
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
