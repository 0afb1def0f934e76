// Whole homes (home_world.h) from the real floorplans: the layout rule's promises (every object
// once, shifted with its room; a door from each room to the corridor; walls that block sight
// and motion; rooms that know their type), its determinism, and the refusal of a missing or
// malformed floorplan, naming the file.
#include "gnnav/sim/home_world.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <queue>
#include <set>

#include "gnnav/common/error.h"
#include "gnnav/sim/floorplans.h"
#include "test_data.h"

namespace gnnav::sim {
namespace {

std::filesystem::path thor() { return gnnav::testing::shared_data() / "thor"; }

// The free cells reachable from `from` by 4-neighbour steps.
std::set<std::pair<int, int>> flood(const runtime::OccupancyGrid& g, runtime::Cell from) {
  std::set<std::pair<int, int>> seen;
  std::queue<runtime::Cell> open;
  open.push(from);
  seen.insert({from.col, from.row});
  while (!open.empty()) {
    const runtime::Cell c = open.front();
    open.pop();
    for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const runtime::Cell n{c.col + dc, c.row + dr};
      if (g.free(n) && seen.insert({n.col, n.row}).second) open.push(n);
    }
  }
  return seen;
}

TEST(HomeWorld, EveryObjectOnceShiftedWithItsRoomAndTyped) {
  GNNAV_REQUIRE_SHARED("thor/scenes/FloorPlan421.json");
  const Home h = load_home(thor(), 21);
  ASSERT_EQ(h.rooms.size(), 4u);
  EXPECT_EQ(h.name, "Home21");
  size_t total = 0;
  std::set<std::string> ids;
  for (const auto& o : h.scene.objects) ids.insert(o.id);
  EXPECT_EQ(ids.size(), h.scene.objects.size());  // unique
  const SearchWorld w = make_home_world(h);
  EXPECT_EQ(w.room_type(), "home");
  const std::vector<std::string> types = {"kitchen", "living_room", "bedroom", "bathroom"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(h.rooms[i].room_type, types[i]);
    const ThorScene room = load_floorplan(thor(), home_floorplans(21)[i]);
    total += room.objects.size();
    for (const auto& o : room.objects) {
      const int k = h.scene.find(room.name + "/" + o.id);
      ASSERT_GE(k, 0) << o.id;
      const auto& m = h.scene.objects[static_cast<size_t>(k)];
      EXPECT_TRUE(m.position.isApprox(home_position(h.rooms[i], o.position), 1e-5f)) << o.id;
      if (h.rooms[i].orientation == 0) {  // the rule's plain case, by hand
        EXPECT_FLOAT_EQ(m.position.x(), o.position.x() + 0.25f * static_cast<float>(h.rooms[i].shift[0]));
        EXPECT_FLOAT_EQ(m.position.z(), o.position.z() + 0.25f * static_cast<float>(h.rooms[i].shift[1]));
      }
      EXPECT_EQ(w.room_type_of_object(k), types[i]);
      if (o.parent >= 0) {
        EXPECT_EQ(m.parents.front(), room.name + "/" + o.parents.front());
      }
    }
  }
  EXPECT_EQ(h.scene.objects.size(), total);
}

TEST(HomeWorld, EveryRoomOpensOntoTheCorridorAndWallsBlockSightBetweenRooms) {
  GNNAV_REQUIRE_SHARED("thor/scenes/FloorPlan421.json");
  int open_rooms = 0, closed_rooms = 0;
  for (int n = 1; n <= 30; ++n) {
    const Home h = load_home(thor(), n);
    const SearchWorld w = make_home_world(h);
    // Every room whose own floorplan world has a free cell opens onto the corridor: from any
    // room's door the robot reaches every other's.
    for (const auto& r : h.rooms) {
      EXPECT_EQ(w.room_type_at(r.door), r.room_type);
      const int plan = std::stoi(r.floorplan.substr(9));
      const SearchWorld own(
          load_floorplan(thor(), plan),
          runtime::load_thor_reachable(reachable_for_scene(thor() / "scenes" / (r.floorplan + ".json"))));
      if (own.grid().count(runtime::CellState::kFree) == 0) {
        ++closed_rooms;
        continue;
      }
      ++open_rooms;
      ASSERT_TRUE(w.grid().free(r.door)) << "Home" << n << ": " << r.floorplan << "'s door is blocked";
      const auto reach = flood(w.grid(), r.door);
      for (const auto& other : h.rooms) {
        if (!w.grid().free(other.door)) continue;
        EXPECT_TRUE(reach.count({other.door.col, other.door.row}))
            << "Home" << n << ": " << r.floorplan << " does not reach " << other.floorplan;
      }
    }
    // No cell of one room sees a cell of another but through a door: in particular no kitchen
    // cell sees into the bathroom across the corridor, two walls away.
    const auto& k = h.rooms[0].extent;
    const auto& b = h.rooms[3].extent;
    int pairs = 0, seen = 0;
    for (int r1 = k[2]; r1 <= k[3]; r1 += 2)
      for (int c1 = k[0]; c1 <= k[1]; c1 += 2)
        for (int r2 = b[2]; r2 <= b[3]; r2 += 2)
          for (int c2 = b[0]; c2 <= b[1]; c2 += 2) {
            if (!w.grid().free({c1, r1}) || !w.grid().free({c2, r2})) continue;
            ++pairs;
            seen += w.line_of_sight({c1, r1}, {c2, r2});
          }
    EXPECT_LT(seen, pairs / 20 + 1) << "Home" << n << ": walls let the kitchen see the bathroom";
    // The corridor is nobody's room; every wall cell blocks sight and is not free.
    const runtime::Cell corridor{h.rooms[0].door.col, h.rooms[0].extent[2] - 2};  // below the wall row
    EXPECT_TRUE(w.grid().free(corridor));
    EXPECT_EQ(w.room_type_at(corridor), "");
    EXPECT_TRUE(w.blocks_sight({h.rooms[0].extent[0], h.rooms[0].extent[2] - 1}) ||
                h.rooms[0].extent[0] == h.rooms[0].door.col);  // the wall row, off the door
    for (size_t i = 0; i < w.walls().size(); ++i)
      if (w.walls()[i]) {
        const runtime::Cell c{static_cast<int>(i % static_cast<size_t>(w.grid().width())),
                              static_cast<int>(i / static_cast<size_t>(w.grid().width()))};
        ASSERT_FALSE(w.grid().free(c));
        ASSERT_TRUE(w.blocks_sight(c));
      }
  }
  // Only floorplans whose own world has no free cell (furniture boxes over the whole floor)
  // stay closed; the counts are the data's.
  EXPECT_GE(open_rooms, 115);
  EXPECT_EQ(open_rooms + closed_rooms, 120);
}

// A later day of a home (home_layouts.h moves objects within each room): the same grid, walls
// and doors, and each room's objects turned and shifted as that room is. Day 0 is the home
// itself; a moved object lands where home_position puts its new place; another floorplan's
// layout is refused by name.
TEST(HomeWorld, ALaterDaysLayoutKeepsTheHomeAndMovesItsObjectsWithTheirRooms) {
  GNNAV_REQUIRE_SHARED("thor/scenes/FloorPlan421.json");
  const Home h = load_home(thor(), 23);  // any home with a turned room exercises the turn
  std::array<ThorScene, 4> rooms;
  for (size_t i = 0; i < 4; ++i) rooms[i] = load_floorplan(thor(), home_floorplans(23)[i]);
  const Home same = rearranged_home(h, rooms);
  ASSERT_EQ(same.scene.objects.size(), h.scene.objects.size());
  for (size_t k = 0; k < h.scene.objects.size(); ++k) {
    EXPECT_EQ(same.scene.objects[k].id, h.scene.objects[k].id);
    EXPECT_TRUE(same.scene.objects[k].position.isApprox(h.scene.objects[k].position, 1e-6f));
    EXPECT_EQ(same.scene.objects[k].box_size, h.scene.objects[k].box_size);
  }
  EXPECT_EQ(same.layout.of_object, h.layout.of_object);
  EXPECT_EQ(same.layout.walls, h.layout.walls);
  for (size_t i = 0; i < 4; ++i) {
    ThorObject* moved = nullptr;
    for (auto& o : rooms[i].objects)
      if (o.pickupable) moved = &o;
    ASSERT_NE(moved, nullptr);
    moved->position += Eigen::Vector3f(0.5f, 0, -0.25f);
    const Home later = rearranged_home(h, rooms);
    const int k = later.scene.find(rooms[i].name + "/" + moved->id);
    ASSERT_GE(k, 0);
    EXPECT_TRUE(later.scene.objects[static_cast<size_t>(k)].position.isApprox(
        home_position(h.rooms[i], moved->position), 1e-5f));
    EXPECT_EQ(later.layout.of_object[static_cast<size_t>(k)], static_cast<int>(i));
  }
  std::swap(rooms[0], rooms[1]);
  try {
    rearranged_home(h, rooms);
    FAIL() << "a living room given for the kitchen was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("FloorPlan23"), std::string::npos) << e.what();
  }
}

TEST(HomeWorld, TheRuleIsDeterministic) {
  GNNAV_REQUIRE_SHARED("thor/scenes/FloorPlan421.json");
  const Home a = load_home(thor(), 7), b = load_home(thor(), 7);
  EXPECT_EQ(a.reachable.cells(), b.reachable.cells());
  EXPECT_EQ(a.layout.walls, b.layout.walls);
  ASSERT_EQ(a.scene.objects.size(), b.scene.objects.size());
  for (size_t i = 0; i < a.scene.objects.size(); ++i)
    EXPECT_EQ(a.scene.objects[i].position, b.scene.objects[i].position);
}

TEST(HomeWorld, AMissingOrMalformedFloorplanIsRefusedByName) {
  const auto dir = std::filesystem::temp_directory_path() / "gnnav_home_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "scenes");
  std::filesystem::create_directories(dir / "reachable");
  auto message = [&] {
    try {
      (void)load_home(dir, 3);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message().find("FloorPlan3.json"), std::string::npos) << message();
  std::ofstream(dir / "scenes" / "FloorPlan3.json") << "{\"objects\": [1, 2";
  EXPECT_NE(message().find("FloorPlan3.json"), std::string::npos) << message();
  try {
    (void)load_home(dir, 31);
    ADD_FAILURE() << "home 31 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1 to 30"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gnnav::sim
