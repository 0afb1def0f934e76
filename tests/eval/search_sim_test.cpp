// The search simulator's geometry on small hand-made floorplans: motion, visibility (field of
// view, range, what blocks sight), closed containers, the shortest path, the success rule and SPL.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "gnnav/common/error.h"
#include "gnnav/eval/detector_params.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/search_episode.h"
#include "gnnav/eval/search_world.h"
#include "gnnav/eval/thor_links.h"
#include "test_data.h"

#include <simdjson.h>
#include <map>
#include <set>

namespace gnnav::eval {
namespace {

using runtime::Action;
using runtime::Cell;
using runtime::Pose;

// A 0.25 m lattice of reachable points: columns 0..w-1 at x = 0.25 c, rows 0..h-1 at z = 0.25 r.
runtime::OccupancyGrid room(int w, int h) {
  std::vector<std::array<double, 2>> xz;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) xz.push_back({0.25 * c, 0.25 * r});
  return runtime::from_reachable_positions(xz, 0.25, 2);
}

ThorObject object(const std::string& id, const std::string& type, double x, double z, double height, double size = 0.2) {
  ThorObject o;
  o.id = id;
  o.type = type;
  o.position = {static_cast<float>(x), static_cast<float>(height / 2), static_cast<float>(z)};
  o.box_center = o.position;
  o.box_size = {static_cast<float>(size), static_cast<float>(height), static_cast<float>(size)};
  o.pickupable = height < 0.3;
  return o;
}

// Grid cell of world (x, z) in the test room (the grid has a 2-cell margin).
Cell at(const SearchWorld& w, double x, double z) { return w.grid().world_to_cell(x, z); }

TEST(SearchWorld, MovesAlongTheHeadingAndStopsAtObstacles) {
  ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Chair|1", "Chair", 0.5, 0.5, 0.9)};  // furniture on a reachable cell
  const SearchWorld w(s, room(6, 6));
  EXPECT_FALSE(w.grid().free(at(w, 0.5, 0.5)));  // the chair stands there now
  const Pose p{at(w, 0, 0.5), 0};                 // facing +x towards the chair, two cells away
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
  ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Fridge|1", "Fridge", 1.0, 1.0, 1.8), object("CounterTop|1", "CounterTop", 1.0, 0.25, 0.9)};
  const SearchWorld w(s, room(9, 9));
  EXPECT_TRUE(w.blocks_sight(at(w, 1.0, 1.0)));   // taller than the camera (1.5 m)
  EXPECT_FALSE(w.blocks_sight(at(w, 1.0, 0.25)));  // a counter is not
  const Pose east{at(w, 0.25, 1.0), 0};
  EXPECT_TRUE(w.in_view(east, {0.75, 1.0}, 2.0));          // ahead
  EXPECT_FALSE(w.in_view(east, {1.5, 1.0}, 2.0));          // behind the fridge
  EXPECT_FALSE(w.in_view(east, {0.75, 1.0}, 0.4));         // out of range
  EXPECT_TRUE(w.in_view(east, {0.75, 1.45}, 2.0));         // 42 degrees off the heading
  EXPECT_FALSE(w.in_view(east, {0.5, 1.5}, 2.0));          // 63 degrees off: outside the 90-degree view
  EXPECT_FALSE(w.in_view({at(w, 0.75, 1.0), 0}, {0.25, 1.0}, 2.0));  // 0.5 m behind the robot
  EXPECT_TRUE(w.in_view(east, {0.1, 1.0}, 2.0));           // behind but within 0.3 m: seen
  const Pose south_row{at(w, 0.25, 0.25), 0};
  EXPECT_TRUE(w.in_view(south_row, {1.75, 0.25}, 2.0));    // over the counter
}

TEST(SearchWorld, ObjectsInClosedContainersAreHiddenFromEveryDetector) {
  ThorScene s;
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
  const SearchWorld w(s, room(9, 9));
  EXPECT_TRUE(w.hidden(1));
  EXPECT_FALSE(w.hidden(3));
  const DetectorParams params;
  const DetectorSimulator ideal(w, params, true);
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
  ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 2.0, 0.0, 0.1)};
  const SearchWorld w(s, room(9, 1));  // a corridor along x
  // From x = 0 to the first cell within 1.0 m of x = 2.0: x = 1.0, 1.0 m of driving.
  ASSERT_TRUE(w.shortest_path_m(at(w, 0, 0), {0}).has_value());
  EXPECT_NEAR(*w.shortest_path_m(at(w, 0, 0), {0}), 1.0, 1e-9);
  EXPECT_NEAR(*w.shortest_path_m(at(w, 1.5, 0), {0}), 0.0, 1e-9);  // already there
  EXPECT_FALSE(w.shortest_path_m(at(w, -1, 0), {0}).has_value());  // not a free cell
}

// Drives a fixed list of actions, then says Done.
class Scripted : public SearchAgent {
 public:
  explicit Scripted(std::deque<Action> actions) : actions_(std::move(actions)) {}
  std::optional<Action> act(const Observation&) override {
    if (actions_.empty()) return std::nullopt;
    const Action a = actions_.front();
    actions_.pop_front();
    return a;
  }

 private:
  std::deque<Action> actions_;
};

TEST(SearchEpisode, SuccessNeedsDoneInReachWhileSeenAndSplComparesWithTheShortestPath) {
  ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 2.0, 0.0, 0.1)};
  const SearchWorld w(s, room(9, 3));
  const DetectorParams params;
  const DetectorSimulator ideal(w, params, true);
  Episode e;
  e.scene = "FloorPlan1";
  e.target = "Apple";
  e.start = {at(w, 0, 0), 0};
  e.shortest_m = *w.shortest_path_m(e.start.cell, {0});
  ASSERT_NEAR(e.shortest_m, 1.0, 1e-9);
  {  // straight there: SPL 1
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead});
    const auto r = run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.steps, 5);  // four moves and Done
    EXPECT_NEAR(r.path_m, 1.0, 1e-9);
    EXPECT_NEAR(r.spl, 1.0, 1e-9);
    EXPECT_EQ(r.path.size(), 5u);
  }
  {  // a detour (up and back down): success, SPL = 1.0 / 1.5
    Scripted a({Action::kRotateLeft, Action::kRotateLeft, Action::kMoveAhead, Action::kRotateRight, Action::kRotateRight,
                Action::kRotateRight, Action::kRotateRight, Action::kMoveAhead, Action::kRotateLeft, Action::kRotateLeft,
                Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead});
    const auto r = run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.success);
    EXPECT_NEAR(r.path_m, 1.5, 1e-9);
    EXPECT_NEAR(r.spl, 1.0 / 1.5, 1e-9);
  }
  {  // Done too far away
    Scripted a({Action::kMoveAhead, Action::kMoveAhead});
    const auto r = run_episode(w, e, a, ideal, 100);
    EXPECT_TRUE(r.done);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.spl, 0);
  }
  {  // in reach but facing away: not seen, so Done fails
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kRotateLeft,
                Action::kRotateLeft, Action::kRotateLeft, Action::kRotateLeft});
    EXPECT_FALSE(run_episode(w, e, a, ideal, 100).success);
  }
  {  // out of budget before Done
    Scripted a({Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead, Action::kMoveAhead});
    const auto r = run_episode(w, e, a, ideal, 4);
    EXPECT_FALSE(r.done);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.steps, 4);
  }
}

TEST(DoneRule, NeedsTwoSightingsInARowAtOnePlace) {
  ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 0.5, 0.0, 0.1)};
  const SearchWorld w(s, room(5, 1));
  DoneRule rule;
  Observation o;
  o.pose = {at(w, 0, 0), 0};
  EXPECT_FALSE(rule.check(w, o, "Apple").has_value());  // nothing seen
  o.detections = {{"Apple", {0.5, 0.0}, 0.05, 0}};
  EXPECT_EQ(rule.check(w, o, "Apple"), std::optional<bool>(false));  // first sighting: look again
  o.detections = {{"Apple", {0.55, 0.0}, 0.05, 0}};
  EXPECT_EQ(rule.check(w, o, "Apple"), std::optional<bool>(true));  // confirmed
  o.detections = {{"Apple", {0.5, 0.6}, 0.05, -1}};
  EXPECT_EQ(rule.check(w, o, "Apple"), std::optional<bool>(false));  // elsewhere: not confirmed
}

TEST(DetectorParams, ReadsTheTableAndNamesTheLineOfABadRow) {
  const auto p = DetectorParams::parse("scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\nkitchen,Apple,29,20,0.592,40,40,326,0.109,1.783\n", "t.csv");
  EXPECT_NEAR(p.get("kitchen", "Apple").true_positive, 0.592, 1e-12);
  EXPECT_NEAR(p.get("kitchen", "Apple").range_m, 1.783, 1e-12);
  EXPECT_EQ(p.get("bedroom", "Apple").true_positive, DetectorParams::kDefault.true_positive);
  try {
    DetectorParams::parse("scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\nkitchen,Apple,29,20,1.5,40,40,326,0.109,1.783\n", "t.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv: line 2, column 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DetectorParams::parse("a,b\n", "t.csv"), Error);
  EXPECT_THROW(DetectorParams::parse("scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\nkitchen,Apple\n", "t.csv"), Error);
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
      ASSERT_EQ(room_type_of(name), std::string(room)) << name;
      const SearchWorld w(load_thor_scene(data / "scenes" / (name + ".json")),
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
