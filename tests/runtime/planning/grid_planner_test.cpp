#include "gnnav/runtime/grid_planner.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "test_data.h"

#include "gnnav/common/error.h"
#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {
namespace {

namespace fs = std::filesystem;
using Status = PlanResult::Status;

// A grid drawn as text the way write_grid_png draws it: the FIRST string is the TOP row (the
// highest z), '.' free, '#' occupied, '?' unknown. Origin (0, 0).
OccupancyGrid ascii_grid(const std::vector<std::string>& rows, double resolution = 1.0) {
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows.at(0).size());
  OccupancyGrid g(0.0, 0.0, resolution, w, h, CellState::kFree);
  for (int i = 0; i < h; ++i) {
    for (int c = 0; c < w; ++c) {
      const char ch = rows[static_cast<std::size_t>(i)].at(static_cast<std::size_t>(c));
      g.set({c, h - 1 - i}, ch == '#' ? CellState::kOccupied : ch == '?' ? CellState::kUnknown : CellState::kFree);
    }
  }
  return g;
}

// Replays the actions from the first state and checks they give the reported states, each on
// a free cell: the plan is executable, not just a list.
void expect_consistent(const OccupancyGrid& g, const PlanResult& r) {
  ASSERT_TRUE(r.found()) << r.reason;
  ASSERT_EQ(r.states.size(), r.actions.size() + 1);
  Pose p = r.states.front();
  for (std::size_t i = 0; i < r.actions.size(); ++i) {
    switch (r.actions[i]) {
      case Action::kRotateLeft: p.heading = (p.heading + 1) % 8; break;
      case Action::kRotateRight: p.heading = (p.heading + 7) % 8; break;
      case Action::kMoveAhead: {
        const auto s = heading_step(p.heading);
        p.cell = {p.cell.col + s[0], p.cell.row + s[1]};
        break;
      }
    }
    EXPECT_EQ(p, r.states[i + 1]) << "after action " << i << " " << action_name(r.actions[i]);
    EXPECT_TRUE(g.free(p.cell));
  }
}

// ---- Grid ----------------------------------------------------------------------------------

TEST(OccupancyGridTest, WorldCellRoundTrip) {
  const OccupancyGrid g(-1.3, 2.7, 0.05, 40, 30, CellState::kFree);
  for (int row = -2; row < 32; row += 3) {
    for (int col = -2; col < 42; col += 5) {
      const auto w = g.cell_center({col, row});
      EXPECT_EQ(g.world_to_cell(w[0], w[1]), (Cell{col, row}));
    }
  }
  // x grows with the column, z with the row; cell (0, 0) starts at the origin.
  EXPECT_EQ(g.world_to_cell(-1.3 + 1e-9, 2.7 + 1e-9), (Cell{0, 0}));
  EXPECT_EQ(g.world_to_cell(-1.3 + 0.051, 2.7 + 0.001), (Cell{1, 0}));
  EXPECT_EQ(g.world_to_cell(-1.3 + 0.001, 2.7 + 0.051), (Cell{0, 1}));
  EXPECT_FALSE(g.contains(g.world_to_cell(-1.31, 2.75)));
  EXPECT_EQ(g.at({-1, 0}), CellState::kUnknown);
  EXPECT_FALSE(g.contains(g.world_to_cell(1e300, std::nan(""))));
}

TEST(OccupancyGridTest, RejectsBadGeometry) {
  EXPECT_THROW(OccupancyGrid(0, 0, 0.0, 2, 2), Error);
  EXPECT_THROW(OccupancyGrid(0, 0, 0.1, -1, 2), Error);
  EXPECT_THROW(OccupancyGrid(0, 0, 0.1, 100000, 100000), Error);
  OccupancyGrid g(0, 0, 0.1, 2, 2);
  EXPECT_THROW(g.set({2, 0}, CellState::kFree), Error);
  EXPECT_THROW(g.inflate(-0.1), Error);
}

TEST(OccupancyGridTest, InflationClosesANarrowGap) {
  // A wall across the middle with a one-cell (0.25 m) gap.
  const OccupancyGrid g = ascii_grid(
      {
          ".......",
          ".......",
          "###.###",
          ".......",
          ".......",
      },
      0.25);
  const GridPlanner before(g);
  EXPECT_TRUE(before.plan({{3, 0}, 2}, std::vector<Pose>{{{3, 4}, 2}}).found());

  // Less than a cell: nothing changes but nothing is lost either.
  const OccupancyGrid thin = g.inflate(0.2);
  EXPECT_EQ(thin.cells(), g.cells());

  // 0.25 m reaches the cells beside the gap (and the edge ring), closing it.
  const OccupancyGrid fat = g.inflate(0.25);
  EXPECT_EQ(fat.at({3, 2}), CellState::kOccupied);  // 0.25 m from the wall cells beside it
  EXPECT_TRUE(fat.free({3, 1}));                    // the diagonal wall cells are 0.35 m away
  EXPECT_EQ(fat.at({1, 0}), CellState::kOccupied);  // 0.25 m from the edge

  // A bigger map: rows 1 and 3 stay free in the interior, the gap does not.
  const OccupancyGrid big = ascii_grid(
                                {
                                    ".........",
                                    ".........",
                                    ".........",
                                    "####.####",
                                    ".........",
                                    ".........",
                                    ".........",
                                },
                                0.25)
                                .inflate(0.25);
  EXPECT_TRUE(big.free({4, 1}));
  EXPECT_TRUE(big.free({4, 5}));
  EXPECT_FALSE(big.free({4, 3}));
  EXPECT_EQ(GridPlanner(big).plan({{4, 1}, 2}, std::vector<Pose>{{{4, 5}, 2}}).status, Status::kNoPath);
}

TEST(OccupancyGridTest, InflationTurnsUnknownIntoOccupied) {
  const OccupancyGrid g = ascii_grid({".....", "..?..", "....."}, 1.0);
  const OccupancyGrid i0 = g.inflate(0.0);
  EXPECT_EQ(i0.at({2, 1}), CellState::kOccupied);
  EXPECT_EQ(i0.count(CellState::kUnknown), 0u);
  const OccupancyGrid i1 = g.inflate(1.0);
  EXPECT_EQ(i1.count(CellState::kFree), 0u);  // every cell is within 1 m of the unknown or the edge
}

// ---- Planner -------------------------------------------------------------------------------

TEST(GridPlannerTest, CorridorThroughAGapHasTheHandComputedLength) {
  const OccupancyGrid g = ascii_grid({
      ".......",  // row 4
      ".......",  // row 3
      "###.###",  // row 2: the only way up is the gap at column 3
      ".......",  // row 1
      ".......",  // row 0
  });
  // By hand, from (0,0) facing +x to (0,4), any heading. The gap can be entered and left only
  // straight up (a diagonal would clip the wall), so the path is (0,0)h0 -> (3,1)h2 -> (3,3)h2
  // -> (0,4):
  //  * to (3,1) facing +z: 3 moves (Chebyshev distance) and 2 turns (h0 to h2) at least;
  //    MoveAhead x2, RotateLeft, MoveAhead (diagonal to (3,1)), RotateLeft achieves 5.
  //  * MoveAhead x2 through the gap: 2.
  //  * to (0,4): 3 moves at least; h3 alone would leave the grid (3 diagonals rise 3 rows),
  //    so h4 is needed, 2 turns: RotateLeft, MoveAhead (diagonal to (2,4)), RotateLeft,
  //    MoveAhead x2 = 5.
  // Total 12 actions.
  const GridPlanner planner(g);
  const PlanResult r = planner.plan({{0, 0}, 0}, [](const Pose& p) { return p.cell == Cell{0, 4}; });
  expect_consistent(g, r);
  EXPECT_EQ(r.actions.size(), 12u);
  EXPECT_DOUBLE_EQ(r.cost, 12.0);
  bool through_gap = false;
  for (const Pose& p : r.states) through_gap |= p.cell == Cell{3, 2};
  EXPECT_TRUE(through_gap);

  // The same goal as a goal set (all 8 headings) uses the heuristic and finds the same length
  // with no more expansions than Dijkstra order.
  std::vector<Pose> goals;
  for (int h = 0; h < 8; ++h) goals.push_back({{0, 4}, h});
  const PlanResult r2 = planner.plan({{0, 0}, 0}, goals);
  expect_consistent(g, r2);
  EXPECT_EQ(r2.actions.size(), 12u);
  EXPECT_LE(r2.expansions, r.expansions);
}

TEST(GridPlannerTest, DiagonalCostOptionChangesTheObjective) {
  // Straight to (4,0) facing +x: 4 moves; no turn. With diagonal cost sqrt(2) nothing changes;
  // to (2,2) facing h1 from h1: 2 diagonal moves, cost 2 or 2*sqrt(2).
  const OccupancyGrid g = ascii_grid({".....", ".....", ".....", ".....", "....."});
  PlannerOptions o;
  o.diagonal_move_cost = std::numbers::sqrt2;
  const PlanResult r = GridPlanner(g, o).plan({{0, 0}, 1}, std::vector<Pose>{{{2, 2}, 1}});
  expect_consistent(g, r);
  EXPECT_EQ(r.actions.size(), 2u);
  EXPECT_NEAR(r.cost, 2 * std::numbers::sqrt2, 1e-12);
}

TEST(GridPlannerTest, RotationsAreCountedAndDirected) {
  const OccupancyGrid g = ascii_grid({".....", ".....", ".....", ".....", "....."});
  const GridPlanner planner(g);
  const Pose start{{2, 2}, 0};
  const auto only = [&](int goal_heading) { return planner.plan(start, std::vector<Pose>{{{2, 2}, goal_heading}}); };
  {
    const PlanResult r = only(4);
    expect_consistent(g, r);
    EXPECT_EQ(r.actions.size(), 4u);  // 180 degrees = 4 x 45
  }
  {
    const PlanResult r = only(2);  // +z is to the left of +x (counter-clockwise)
    expect_consistent(g, r);
    EXPECT_EQ(r.actions, (std::vector<Action>{Action::kRotateLeft, Action::kRotateLeft}));
  }
  {
    const PlanResult r = only(7);
    expect_consistent(g, r);
    EXPECT_EQ(r.actions, (std::vector<Action>{Action::kRotateRight}));
  }
  {
    const PlanResult r = only(0);  // already there
    ASSERT_TRUE(r.found());
    EXPECT_TRUE(r.actions.empty());
    EXPECT_EQ(r.states, (std::vector<Pose>{start}));
  }
  {
    // Behind the robot: turn around (4) and walk 2, or walk... no shorter way exists.
    const PlanResult r = planner.plan(start, std::vector<Pose>{{{0, 2}, 4}});
    expect_consistent(g, r);
    EXPECT_EQ(r.actions.size(), 6u);
  }
  EXPECT_DOUBLE_EQ(thor_rotation_y(0), 90.0);
  EXPECT_DOUBLE_EQ(thor_rotation_y(2), 0.0);
  EXPECT_DOUBLE_EQ(thor_rotation_y(6), 180.0);
  EXPECT_DOUBLE_EQ(thor_rotation_y(7), 135.0);
}

TEST(GridPlannerTest, UnreachableAndInvalidRequestsReportWhy) {
  const OccupancyGrid g = ascii_grid({".....", "#####", "....."});
  const GridPlanner planner(g);
  const PlanResult none = planner.plan({{0, 0}, 0}, std::vector<Pose>{{{0, 2}, 0}});
  EXPECT_EQ(none.status, Status::kNoPath);
  EXPECT_FALSE(none.found());
  EXPECT_NE(none.reason.find("no goal is reachable"), std::string::npos) << none.reason;
  EXPECT_TRUE(none.actions.empty());
  EXPECT_EQ(none.expansions, 5 * 8);  // exactly the bottom row's poses

  EXPECT_EQ(planner.plan({{0, 1}, 0}, std::vector<Pose>{{{0, 2}, 0}}).status, Status::kInvalidStart);
  EXPECT_EQ(planner.plan({{9, 9}, 0}, std::vector<Pose>{{{0, 2}, 0}}).status, Status::kInvalidStart);
  EXPECT_EQ(planner.plan({{0, 0}, 8}, std::vector<Pose>{{{0, 2}, 0}}).status, Status::kInvalidStart);
  EXPECT_EQ(planner.plan({{0, 0}, 0}, std::vector<Pose>{}).status, Status::kNoGoal);
  EXPECT_EQ(planner.plan({{0, 0}, 0}, std::vector<Pose>{{{0, 1}, 0}}).status, Status::kNoGoal);
  EXPECT_EQ(planner.plan({{0, 0}, 0}, std::function<bool(const Pose&)>{}).status, Status::kNoGoal);

  PlannerOptions tiny;
  tiny.max_expansions = 3;
  const OccupancyGrid open(0, 0, 1.0, 50, 50, CellState::kFree);
  const PlanResult cut = GridPlanner(open, tiny).plan({{0, 0}, 0}, std::vector<Pose>{{{49, 49}, 0}});
  EXPECT_EQ(cut.status, Status::kBudgetExhausted);
  EXPECT_EQ(cut.expansions, 3);

  PlannerOptions bad;
  bad.rotation_cost = 0;
  EXPECT_EQ(GridPlanner(open, bad).plan({{0, 0}, 0}, std::vector<Pose>{{{1, 1}, 0}}).status, Status::kInvalidOptions);
}

// ---- Viewpoints ----------------------------------------------------------------------------

TEST(ViewpointTest, WithinRangeAndFacingTheObject) {
  OccupancyGrid g(0.0, 0.0, 0.25, 11, 11, CellState::kFree);
  g.set({5, 5}, CellState::kOccupied);  // the object itself (a table, say)
  const std::array<double, 2> object = g.cell_center({5, 5});
  const std::vector<Pose> vps = viewpoints(g, object);
  // Lattice points with dc^2 + dr^2 <= 16 (1.0 m = 4 cells), minus the object's cell: 49 - 1.
  EXPECT_EQ(vps.size(), 48u);
  double last = 0;
  for (const Pose& p : vps) {
    const auto c = g.cell_center(p.cell);
    const double dist = std::hypot(c[0] - object[0], c[1] - object[1]);
    EXPECT_LE(dist, 1.0 + 1e-9);
    EXPECT_GE(dist, last);  // nearest first
    last = dist;
    const double bearing = std::atan2(object[1] - c[1], object[0] - c[0]);
    const double facing = p.heading * std::numbers::pi / 4;
    const double err = std::abs(std::remainder(bearing - facing, 2 * std::numbers::pi));
    EXPECT_LE(err, std::numbers::pi / 8 + 1e-9) << p.cell.col << "," << p.cell.row;
  }
  auto heading_at = [&](Cell c) {
    for (const Pose& p : vps) {
      if (p.cell == c) return p.heading;
    }
    return -1;
  };
  EXPECT_EQ(heading_at({1, 5}), 0);                                         // west of it, 1.0 m: face +x
  EXPECT_EQ(heading_at({5, 9}), 6);                                         // north (+z) of it: face -z
  EXPECT_EQ(heading_at({7, 7}), 5);                                         // north-east: face south-west
  EXPECT_EQ(heading_at({8, 8}), -1);                                        // 1.06 m: too far
  EXPECT_EQ(vps.front().cell.row == 5 || vps.front().cell.col == 5, true);  // 0.25 m away

  ViewpointOptions near;
  near.max_distance_m = 0.3;
  EXPECT_EQ(viewpoints(g, object, near).size(), 4u);
  near.max_distance_m = -1;
  EXPECT_THROW(viewpoints(g, object, near), Error);
}

TEST(ViewpointTest, WallBlocksLineOfSight) {
  OccupancyGrid g = ascii_grid({
      "...........",
      "...........",
      "...#.......",
      "...#.......",
      "...#.......",
      "...#.o.....",  // row 5; 'o' = the object at (5,5), free here
      "...#.......",
      "...#.......",
      "...#.......",
      "...........",
      "...........",
  });
  const std::array<double, 2> object = g.cell_center({5, 5});
  EXPECT_FALSE(line_of_sight(g, {1, 5}, {5, 5}));
  EXPECT_TRUE(line_of_sight(g, {9, 5}, {5, 5}));
  EXPECT_TRUE(line_of_sight(g, {4, 5}, {5, 5}));
  g.set({5, 5}, CellState::kOccupied);  // the object's own cell never blocks
  EXPECT_TRUE(line_of_sight(g, {9, 5}, {5, 5}));

  ViewpointOptions o;
  o.max_distance_m = 4.0;  // 4 cells at 1 m
  auto has = [](const std::vector<Pose>& v, Cell c) {
    for (const Pose& p : v) {
      if (p.cell == c) return true;
    }
    return false;
  };
  const std::vector<Pose> seen = viewpoints(g, object, o);
  EXPECT_FALSE(has(seen, {1, 5}));
  EXPECT_FALSE(has(seen, {2, 5}));
  EXPECT_TRUE(has(seen, {4, 5}));
  EXPECT_TRUE(has(seen, {9, 5}));
  o.require_line_of_sight = false;
  EXPECT_TRUE(has(viewpoints(g, object, o), {1, 5}));
}

TEST(ViewpointTest, PlanToViewpointEndsFacingTheObject) {
  const OccupancyGrid g = ascii_grid({
      ".......",
      ".......",
      "###.###",
      ".......",
      ".......",
  });
  const GridPlanner planner(g);
  const std::array<double, 2> object = g.cell_center({6, 4});
  ViewpointOptions o;
  o.max_distance_m = 1.0;
  const PlanResult r = planner.plan_to_viewpoint({{0, 0}, 0}, object, o);
  expect_consistent(g, r);
  const Pose end = r.states.back();
  const auto c = g.cell_center(end.cell);
  EXPECT_LE(std::hypot(c[0] - object[0], c[1] - object[1]), 1.0 + 1e-9);
  EXPECT_EQ(end.heading, heading_towards(c, object));

  // Nothing free near the object: no viewpoint, a reason, no crash.
  const OccupancyGrid solid(0, 0, 1.0, 5, 5, CellState::kOccupied);
  const PlanResult none = GridPlanner(solid).plan_to_viewpoint({{0, 0}, 0}, {2.5, 2.5});
  EXPECT_FALSE(none.found());
  EXPECT_FALSE(none.reason.empty());
  OccupancyGrid one = solid;
  one.set({0, 0}, CellState::kFree);
  const PlanResult far = GridPlanner(one).plan_to_viewpoint({{0, 0}, 0}, {4.5, 4.5});
  EXPECT_EQ(far.status, Status::kNoGoal);
  EXPECT_NE(far.reason.find("no free cell within"), std::string::npos);
}

// ---- AI2-THOR reachable grids --------------------------------------------------------------

TEST(ThorReachableTest, FromPointsMarksThemFree) {
  const OccupancyGrid g = from_reachable_positions({{1.5, -2.0}, {1.75, -2.0}, {1.75, -1.75}, {1.75, -1.75}}, 0.25);
  EXPECT_EQ(g.width(), 2 + 4);
  EXPECT_EQ(g.height(), 2 + 4);
  EXPECT_EQ(g.count(CellState::kFree), 3u);
  EXPECT_TRUE(g.free(g.world_to_cell(1.5, -2.0)));
  EXPECT_TRUE(g.free(g.world_to_cell(1.75, -1.75)));
  EXPECT_FALSE(g.free(g.world_to_cell(1.5, -1.75)));
  const auto c = g.cell_center(g.world_to_cell(1.5, -2.0));  // points are cell centres
  EXPECT_NEAR(c[0], 1.5, 1e-12);
  EXPECT_NEAR(c[1], -2.0, 1e-12);
  EXPECT_THROW(from_reachable_positions({}, 0.25), Error);
  EXPECT_THROW(from_reachable_positions({{0, 0}}, 0.0), Error);
  EXPECT_THROW(from_reachable_positions({{0, 0}, {1e9, 0}}, 0.25), Error);
}

TEST(ThorReachableTest, MalformedFilesNameTheFileAndOffset) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("gnnav_maps_thor_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto check = [&](const std::string& name, const std::string& text, const std::string& needle) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    try {
      load_thor_reachable(p);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  check("trunc.json", R"({"grid_size": 0.25, "reachable_xz": [[1, 2], )", "byte");
  check("nogrid.json", R"({"reachable_xz": [[1, 2]]})", "grid_size");
  check("pair.json", R"({"grid_size": 0.25, "reachable_xz": [[1, 2], [3]]})", "byte 45: reachable_xz[1]");
  check("empty.json", R"({"grid_size": 0.25, "reachable_xz": []})", "empty");
  EXPECT_THROW(load_thor_reachable(dir / "missing.json"), Error);
}

TEST(ThorReachableTest, FloorPlan1LoadsAndConnectsFarCells) {
  const fs::path path = ::gnnav::testing::shared_data() / "thor" / "reachable" / "FloorPlan1.json";
  GNNAV_REQUIRE_FILE(path);
  const OccupancyGrid g = load_thor_reachable(path);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.25);
  EXPECT_GE(g.count(CellState::kFree), 100u);  // FloorPlan1 (a kitchen) has 129 positions
  // The two free cells farthest apart (Chebyshev), then a plan between them.
  std::vector<Cell> free_cells;
  for (int r = 0; r < g.height(); ++r) {
    for (int c = 0; c < g.width(); ++c) {
      if (g.free({c, r})) free_cells.push_back({c, r});
    }
  }
  Cell a = free_cells.front(), b = free_cells.front();
  int best = -1;
  for (const Cell& p : free_cells) {
    for (const Cell& q : free_cells) {
      const int d = std::max(std::abs(p.col - q.col), std::abs(p.row - q.row));
      if (d > best) best = d, a = p, b = q;
    }
  }
  EXPECT_GE(best, 8);  // 2 m or more apart
  std::vector<Pose> goals;
  for (int h = 0; h < 8; ++h) goals.push_back({b, h});
  const PlanResult r = GridPlanner(g).plan({a, 0}, goals);
  expect_consistent(g, r);
  EXPECT_GE(r.actions.size(), static_cast<std::size_t>(best));
}

}  // namespace
}  // namespace gnnav::runtime
