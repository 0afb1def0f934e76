#pragma once
// A home of four real AI2-THOR rooms around a corridor: home N is the kitchen FloorPlanN, the
// living room FloorPlan(200+N), the bedroom FloorPlan(300+N) and the bathroom FloorPlan(400+N).
// Homes 1-20 are for choosing and tuning, 21-30 the test set.
//
// The layout rule, in cells of the floorplans' own 0.25 m grid (every reachable position is on
// it, so a shift by whole cells keeps it):
//   - A room's extent is the bounding box of its reachable cells and of its objects' boxes
//     (the floor's aside), one cell wider on every side.
//   - A corridor runs along x, `corridor_cells` wide (rows 0 .. corridor_cells-1). The kitchen
//     and the living room stand north of it (above its last row, one wall row between), the
//     bedroom and the bathroom south of it (below row 0, one wall row between); in each row left
//     to right in that order, one wall column apart, the first at column 0. The corridor spans
//     every room's columns.
//   - A room's door is the reachable cell nearest the corridor (ties: nearest the middle of the
//     room's columns) whose straight run of cells to the corridor crosses no furniture on the
//     floor; that run, through the room's margin and the wall row, becomes free floor. A room
//     whose corridor side has no such cell (furniture, windows and decor along the whole wall) is
//     turned until one has: mirrored north-south, then transposed (x and z swapped), then both;
//     a mirror image of a room is a room too. This happens before its extent is placed. If no
//     turn has one (furniture over the whole floor), the nearest cell as the room is: the room
//     is then as closed as its own floorplan's world is.
//   - Every cell of the home that is not in a room's extent, the corridor or a door is a wall:
//     it blocks sight and the robot cannot stand on it. Inside a room the floorplan's own
//     reachable cells are the free ones, as in the single rooms.
// Every object keeps its scene data, with its id prefixed by its floorplan ("FloorPlan21/...",
// so ids are unique and its parents follow) and its position and box shifted with its room.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/sim/search_world.h"
#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

struct HomeOptions {
  int corridor_cells = 4;  // the corridor's width in cells (1.0 m)
};

struct HomeRoom {
  std::string floorplan, room_type;  // "FloorPlan221", "living_room"
  int orientation = 0;               // 0 as is, 1 mirrored, 2 transposed, 3 transposed and mirrored
  std::array<int, 2> shift{};        // the cells its coordinates moved by (columns, rows), after turning
  std::array<int, 4> extent{};       // grid cells: first column, last column, first row, last row
  runtime::Cell door;                // the grid cell of its own the door starts from
};

struct Home {
  std::string name;                  // "Home21"
  ThorScene scene;                   // the four rooms' objects (ids prefixed, sorted)
  runtime::OccupancyGrid reachable;  // where the robot may stand: the rooms' cells, the corridor, the doors
  std::vector<HomeRoom> rooms;       // kitchen, living room, bedroom, bathroom
  WorldRooms layout;                 // room per object and per cell, and the walls (SearchWorld)
};

// The rooms of home N (1-30), read from DATA/scenes and DATA/reachable. Throws gnnav::Error
// naming the file of a missing or malformed floorplan.
Home load_home(const std::filesystem::path& data, int number, const HomeOptions& options = {});

// The same home (its grid, walls and doors) with each room's objects from `layouts` (a later
// day of that room's floorplan, home_layouts.h; kitchen, living room, bedroom, bathroom), turned
// and shifted as the home's rooms are. Throws gnnav::Error for a layout of another floorplan.
Home rearranged_home(const Home& home, const std::array<ThorScene, 4>& layouts);

// The world of a home: its scene, grid and rooms (walls block sight, rates follow the rooms).
SearchWorld make_home_world(const Home& home, SearchWorldOptions options = {});

// Where a point of a room's own floorplan (metres) stands in the home: turned, then shifted.
Eigen::Vector3f home_position(const HomeRoom& room, const Eigen::Vector3f& in_room);

// A home set of `gnnav eval search --homes`: "cos" (COS-POMDP's three targets per room type, each
// searched in the whole home) or "all" (every pickupable type present), then a range of homes:
// cos21-30, all1-20, ... (a bare range is cos). Throws gnnav::Error naming the text otherwise.
struct HomeSet {
  bool cos_targets = true;
  std::vector<int> homes;
};
HomeSet parse_home_set(const std::string& set);

// The floorplans of home N, in the order of Home::rooms.
std::array<int, 4> home_floorplans(int number);

}  // namespace gnnav::sim
