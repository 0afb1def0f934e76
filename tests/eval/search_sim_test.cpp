// The search simulator's geometry on small hand-made floorplans: motion, visibility (field of
// view, range, what blocks sight), closed containers, the shortest path, the success rule and SPL.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/known_map.h"
#include "gnnav/sim/search_episode.h"
#include "gnnav/sim/search_world.h"
#include "gnnav/sim/thor_links.h"
#include "test_data.h"
#include "toy_world.h"

#include <simdjson.h>
#include <map>
#include <set>

namespace gnnav::eval {
namespace {

using runtime::Action;
using runtime::Cell;
using runtime::Pose;

using toy::at;
using toy::object;
using toy::room;

TEST(SearchWorld, MovesAlongTheHeadingAndStopsAtObstacles) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Chair|1", "Chair", 0.5, 0.5, 0.9)};  // furniture on a reachable cell
  const sim::SearchWorld w(s, room(6, 6));
  EXPECT_FALSE(w.grid().free(at(w, 0.5, 0.5)));  // the chair stands there now
  const Pose p{at(w, 0, 0.5), 0};                // facing +x towards the chair, two cells away
  const Pose p1 = w.step(p, Action::kMoveAhead);
  EXPECT_EQ(p1.cell, at(w, 0.25, 0.5));
  EXPECT_DOUBLE_EQ(w.move_length(p, p1), 0.25);
  EXPECT_EQ(w.step(p1, Action::kMoveAhead), p1);  // blocked by the chair: the robot stays
  EXPECT_EQ(w.step(p1, Action::kRotateLeft).heading, 1);
  EXPECT_EQ(w.step(p, Action::kRotateRight).heading, 7);
  // A diagonal step must not cut past the chair's cell.
  const Pose d{at(w, 0.25, 0.25), 1};  // heading +x+z: cuts past (0.5, 0.25) and (0.25, 0.5)
  EXPECT_EQ(w.step({at(w, 0.25, 0.75), 7}, Action::kMoveAhead).cell, at(w, 0.25, 0.75));  // +x-z: onto the chair
  EXPECT_EQ(w.step(d, Action::kMoveAhead).cell, d.cell);                                  // +x+z: onto the chair
  // ... and one that cuts past it: from (0.25, 0.75) heading +x+z to (0.5, 1.0) is fine, but
  // from (0.75, 0.25) heading -x+z to (0.5, 0.5) is the chair and from (0.75, 0.75) heading
  // -x-z to (0.5, 0.5) too; from (0.25, 0.25) to (0.5, 0.0) heading +x-z passes (0.5, 0.25)
  // and (0.25, 0.0), both free.
  EXPECT_EQ(w.step({at(w, 0.25, 0.25), 7}, Action::kMoveAhead).cell, at(w, 0.5, 0.0));
  // Cutting the chair's corner: from (0.25, 0.5) heading +x+z to (0.5, 0.75) passes the chair.
  EXPECT_EQ(w.step({at(w, 0.25, 0.5), 1}, Action::kMoveAhead).cell, at(w, 0.25, 0.5));
  const Pose diag = w.step({at(w, 0, 0), 1}, Action::kMoveAhead);
  EXPECT_EQ(diag.cell, at(w, 0.25, 0.25));
  EXPECT_NEAR(w.move_length({at(w, 0, 0), 1}, diag), 0.25 * std::sqrt(2.0), 1e-12);
  // Off the reachable area: blocked.
  EXPECT_EQ(w.step({at(w, 0, 0), 4}, Action::kMoveAhead).cell, at(w, 0, 0));
}

TEST(SearchWorld, SeesWithinTheFieldOfViewAndRangeAndNotThroughTallObjects) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Fridge|1", "Fridge", 1.0, 1.0, 1.8), object("CounterTop|1", "CounterTop", 1.0, 0.25, 0.9)};
  const sim::SearchWorld w(s, room(9, 9));
  EXPECT_TRUE(w.blocks_sight(at(w, 1.0, 1.0)));    // taller than the camera (1.5 m)
  EXPECT_FALSE(w.blocks_sight(at(w, 1.0, 0.25)));  // a counter is not
  const Pose east{at(w, 0.25, 1.0), 0};
  EXPECT_TRUE(w.in_view(east, {0.75, 1.0}, 2.0));                    // ahead
  EXPECT_FALSE(w.in_view(east, {1.5, 1.0}, 2.0));                    // behind the fridge
  EXPECT_FALSE(w.in_view(east, {0.75, 1.0}, 0.4));                   // out of range
  EXPECT_TRUE(w.in_view(east, {0.75, 1.45}, 2.0));                   // 42 degrees off the heading
  EXPECT_FALSE(w.in_view(east, {0.5, 1.5}, 2.0));                    // 63 degrees off: outside the 90-degree view
  EXPECT_FALSE(w.in_view({at(w, 0.75, 1.0), 0}, {0.25, 1.0}, 2.0));  // 0.5 m behind the robot
  EXPECT_TRUE(w.in_view(east, {0.1, 1.0}, 2.0));                     // behind but within 0.3 m: seen
  const Pose south_row{at(w, 0.25, 0.25), 0};
  EXPECT_TRUE(w.in_view(south_row, {1.75, 0.25}, 2.0));  // over the counter
}

TEST(SearchWorld, ObjectsInClosedContainersAreHiddenFromEveryDetector) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  auto fridge = object("Fridge|1", "Fridge", 1.0, 1.0, 0.25, 0.1);  // low, so it blocks nothing
  fridge.pickupable = false;
  fridge.openable = true;
  fridge.is_open = false;
  auto drawer = object("Drawer|1", "Drawer", 0.5, 1.0, 0.25, 0.1);
  drawer.pickupable = false;
  drawer.openable = true;
  drawer.is_open = true;
  auto egg = object("Egg|1", "Egg", 1.0, 1.0, 0.05);
  egg.parents = {"Fridge|1"};
  auto spoon = object("Spoon|1", "Spoon", 0.5, 1.0, 0.05);
  spoon.parents = {"Drawer|1"};
  s.objects = {drawer, egg, fridge, spoon};  // sorted by id, as the reader leaves them
  const sim::SearchWorld w(s, room(9, 9));
  EXPECT_TRUE(w.hidden(1));
  EXPECT_FALSE(w.hidden(3));
  const runtime::DetectorProfile params;
  const sim::DetectorSimulator ideal(w, params, true);
  Rng rng(1);
  std::vector<std::string> seen;
  for (const auto& d : ideal.observe({at(w, 0.0, 1.0), 0}, rng)) seen.push_back(d.type);
  EXPECT_NE(std::find(seen.begin(), seen.end(), "Spoon"), seen.end());
  EXPECT_EQ(std::find(seen.begin(), seen.end(), "Egg"), seen.end());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "Fridge"), seen.end());
  // No path ends at a hidden object.
  EXPECT_FALSE(w.shortest_path_m(at(w, 0, 0), {1}).has_value());
}

TEST(SearchWorld, ShortestPathIsToTheNearestCellInReachWithLineOfSight) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 2.0, 0.0, 0.1)};
  const sim::SearchWorld w(s, room(9, 1));  // a corridor along x
  // From x = 0 to the first cell within 1.0 m of x = 2.0: x = 1.0, 1.0 m of driving.
  ASSERT_TRUE(w.shortest_path_m(at(w, 0, 0), {0}).has_value());
  EXPECT_NEAR(*w.shortest_path_m(at(w, 0, 0), {0}), 1.0, 1e-9);
  EXPECT_NEAR(*w.shortest_path_m(at(w, 1.5, 0), {0}), 0.0, 1e-9);  // already there
  EXPECT_FALSE(w.shortest_path_m(at(w, -1, 0), {0}).has_value());  // not a free cell
}

// Drives a fixed list of actions, then says Done.
class Scripted : public sim::SearchAgent {
 public:
  explicit Scripted(std::deque<Action> actions) : actions_(std::move(actions)) {}
  std::optional<Action> act(const sim::Observation&) override {
    if (actions_.empty()) return std::nullopt;
    const Action a = actions_.front();
    actions_.pop_front();
    return a;
  }

 private:
  std::deque<Action> actions_;
};

TEST(SearchEpisode, SuccessNeedsDoneInReachWhileSeenAndSplComparesWithTheShortestPath) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 2.0, 0.0, 0.1)};
  const sim::SearchWorld w(s, room(9, 3));
  const runtime::DetectorProfile params;
  const sim::DetectorSimulator ideal(w, params, true);
  sim::Episode e;
  e.scene = "FloorPlan1";
  e.target = "Apple";
  e.start = {at(w, 0, 0), 0};
  e.shortest_m = *w.shortest_path_m(e.start.cell, {0});
  ASSERT_NEAR(e.shortest_m, 1.0, 1e-9);
  {  // straight there: SPL 1
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead});
    const auto r = sim::run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.steps, 5);  // four moves and Done
    EXPECT_NEAR(r.path_m, 1.0, 1e-9);
    EXPECT_NEAR(r.spl, 1.0, 1e-9);
    EXPECT_EQ(r.path.size(), 5u);
  }
  {  // a detour (up and back down): success, SPL = 1.0 / 1.5
    Scripted a({Action::kRotateLeft, Action::kRotateLeft, Action::kMoveAhead, Action::kRotateRight,
                Action::kRotateRight, Action::kRotateRight, Action::kRotateRight, Action::kMoveAhead,
                Action::kRotateLeft, Action::kRotateLeft, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead,
                Action::kMoveAhead});
    const auto r = sim::run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.success);
    EXPECT_NEAR(r.path_m, 1.5, 1e-9);
    EXPECT_NEAR(r.spl, 1.0 / 1.5, 1e-9);
  }
  {  // Done too far away
    Scripted a({Action::kMoveAhead, Action::kMoveAhead});
    const auto r = sim::run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.done);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.spl, 0);
  }
  {  // in reach but facing away: not seen, so Done fails
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kRotateLeft,
                Action::kRotateLeft, Action::kRotateLeft, Action::kRotateLeft});
    EXPECT_FALSE(sim::run_episode(w, e, a, ideal, 100).success);
  }
  {  // out of budget before Done
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead});
    const auto r = sim::run_episode(w, e, a, ideal, 4);
    EXPECT_FALSE(r.done);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.steps, 4);
  }
}

// The success rule is ground truth: a detector that never fires does not stop a Done in reach
// from succeeding, and a target in a closed container is never a success.
TEST(SearchEpisode, SuccessIsGroundTruthNotTheDetectorsDraw) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  auto box = object("Cabinet|1", "Cabinet", 1.0, 0.5, 0.25, 0.1);
  box.pickupable = false;
  box.openable = true;
  auto hidden = object("Apple|2", "Apple", 1.0, 0.5, 0.05);
  hidden.parents = {"Cabinet|1"};
  s.objects = {object("Apple|1", "Apple", 1.0, 0.0, 0.1), hidden, box};
  const sim::SearchWorld w(s, room(9, 3));
  const auto blind = runtime::DetectorProfile::parse(
      "scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\nkitchen,Apple,0,1,0.0,0,0,1,0.0,2.0\n", "t.csv");
  const sim::DetectorSimulator never(w, blind, false);
  sim::Episode e;
  e.scene = "FloorPlan1";
  e.target = "Apple";
  e.start = {at(w, 0.25, 0), 0};
  e.shortest_m = 0;
  Scripted facing({});
  const auto r = sim::run_episode(w, e, facing, never, 100);
  EXPECT_TRUE(r.success);  // 0.75 m ahead, in view, never detected
  EXPECT_TRUE(w.success_at({at(w, 0.25, 0), 0}, "Apple"));
  EXPECT_FALSE(w.success_at({at(w, 0.25, 0), 4}, "Apple"));  // facing away
  EXPECT_FALSE(
      w.success_at({at(w, 0.75, 0.5), 0}, "Apple"));  // next to the closed cabinet's apple, the other out of view
}

// What the robot knows: furniture (pushable or not) and fixtures, never what people carry about,
// never the target's type or category.
TEST(KnownMap, HoldsFurnitureAndFixturesOnlyAndNeverTheTarget) {
  sim::ThorScene s;
  s.name = "FloorPlan401";
  auto fixed = [](const std::string& id, const std::string& type) {
    sim::ThorObject o = object(id, type, 0.5, 0.5, 0.9);
    o.pickupable = false;
    return o;
  };
  sim::ThorObject bowl = fixed("Bowl|1", "Bowl");
  bowl.pickupable = true;  // a receptacle people carry about
  bowl.receptacle = true;
  sim::ThorObject chair = fixed("Chair|1", "Chair");
  chair.moveable = true;  // pushable furniture: known
  s.objects = {bowl,
               chair,
               fixed("CounterTop|1", "CounterTop"),
               fixed("Faucet|1", "Faucet"),
               fixed("Floor|1", "Floor"),
               object("Soap|1", "SoapBar", 0.5, 0.5, 0.05),
               fixed("Sink|1", "Sink"),
               fixed("SinkBasin|1", "SinkBasin")};
  const sim::CategoryOf categories = {{"CounterTop", 1}, {"Faucet", 7},  {"Sink", 7},
                                      {"SinkBasin", 7},  {"SoapBar", 3}, {"Bowl", 4}};
  auto types = [&](const std::string& target) {
    std::vector<std::string> out;
    for (int i : sim::known_objects(s, target, categories)) out.push_back(s.objects[static_cast<size_t>(i)].type);
    return out;
  };
  EXPECT_EQ(types("SoapBar"), (std::vector<std::string>{"Chair", "CounterTop", "Faucet", "Sink", "SinkBasin"}));
  // A fixture target: its own instances are unknown, and so is everything of its category.
  EXPECT_EQ(types("Faucet"), (std::vector<std::string>{"Chair", "CounterTop"}));
  EXPECT_EQ(types("Television"), (std::vector<std::string>{"Chair", "CounterTop", "Faucet", "Sink",
                                                           "SinkBasin"}));  // unmapped: by type only
  EXPECT_TRUE(sim::reveals_target(s.objects[6], "Faucet", categories));
  EXPECT_FALSE(sim::reveals_target(s.objects[2], "Faucet", categories));
}

// Over every episode of the test set, with every type mapped onto a few shared categories so
// that categories collide often: no known map holds an object of the target's type or category.
TEST(KnownMap, NeverHoldsTheTargetInAnyEpisodeOfTheTestSet) {
  GNNAV_REQUIRE_SHARED("thor/scenes/FloorPlan21.json");
  const auto data = ::gnnav::testing::shared_data() / "thor";
  int checked = 0;
  for (int n : sim::floorplan_range("21-30")) {
    const sim::ThorScene scene = sim::load_floorplan(data, n);
    sim::CategoryOf categories;
    for (const auto& o : scene.objects) categories[o.type] = static_cast<int32_t>(fnv1a64(o.type) % 7);
    std::set<std::string> targets;
    for (const auto& o : scene.objects) targets.insert(o.type);
    for (const auto& t : targets) {
      for (int i : sim::known_objects(scene, t, categories)) {
        const sim::ThorObject& o = scene.objects[static_cast<size_t>(i)];
        ASSERT_NE(o.type, t) << scene.name;
        ASSERT_NE(categories[o.type], categories[t]) << scene.name << " " << t << " " << o.type;
        ASSERT_FALSE(o.pickupable || o.type == "Floor") << scene.name << " " << o.type;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

// The real floorplans: everything containment.json puts inside an openable container is hidden
// by the simulator (which reads the scenes' parentReceptacles and isOpen), floorplan by
// floorplan. containment.json covers only some types (Cup, Knife, Egg, ...); 5 of its 130
// entries name a content the scene does not parent to that container (a Floor or a CounterTop
// "in" a Cabinet, a CoffeeTable in a Box, ...), and those are counted, not checked.
TEST(SearchWorld, HidesWhatContainmentJsonPutsInClosedContainers) {
  GNNAV_REQUIRE_SHARED("thor/containment.json");
  const auto data = ::gnnav::testing::shared_data() / "thor";
  simdjson::dom::parser parser;
  const simdjson::dom::element doc = parser.load((data / "containment.json").string());
  int plans_checked = 0, entries = 0, agreeing = 0;
  for (auto [room, plans] : doc.get_object()) {
    for (auto [plan, containers] : plans.get_object()) {
      const std::string name(plan);
      ASSERT_EQ(sim::room_type_of(name), std::string(room)) << name;
      const sim::SearchWorld w(sim::load_thor_scene(data / "scenes" / (name + ".json")),
                               runtime::load_thor_reachable(data / "reachable" / (name + ".json")));
      ++plans_checked;
      for (auto [container, types] : containers.get_object()) {
        std::set<std::string> contents;
        for (auto t : types.get_array()) contents.insert(std::string(std::string_view(t)));
        for (const auto& type : contents) {
          ++entries;
          bool in_scene = false, hidden = false;
          for (int o : w.objects_of_type(type))
            for (const auto& pid : w.scene().objects[static_cast<size_t>(o)].parents) {
              const int p = w.scene().find(pid);
              if (p < 0 || w.scene().objects[static_cast<size_t>(p)].type != container) continue;
              in_scene = true;
              hidden = hidden || w.hidden(o);
            }
          if (!in_scene) continue;
          ++agreeing;
          EXPECT_TRUE(hidden) << name << ": the " << type << " in the " << container << " is visible";
        }
      }
    }
  }
  EXPECT_EQ(plans_checked, 120);
  EXPECT_GE(agreeing, entries * 95 / 100) << agreeing << " of " << entries << " entries agree with the scenes";
}

}  // namespace
}  // namespace gnnav::eval
