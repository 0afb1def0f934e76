#pragma once
// The object-search simulator's world: one AI2-THOR floorplan on a 0.25 m grid.
//
// Cells. A cell is free (the robot may stand there) when AI2-THOR reports it reachable and no
// furniture stands on it: a non-pickupable object whose box reaches below kFloorClearance_m
// and covers the cell centre. A cell blocks sight when a tall object covers it (its box top is
// above the camera, options.camera_height_m); counters, tables and beds do not block, fridges,
// cabinets on the wall and shelving units do. There are no wall objects in the scene data; the
// rooms are single rooms, so nothing lies behind a wall.
//
// The robot. A pose is a free cell and one of 8 headings (runtime::Pose). MoveAhead goes one
// cell along the heading (0.25 m, or 0.35 m on a diagonal) if that cell is free, and a diagonal
// step also needs both cells it cuts past free; otherwise the robot stays (and the step still
// counts). RotateLeft and RotateRight turn 45 degrees.
//
// Seeing. An object is in view when its centre is within 45 degrees of the heading (90-degree
// field of view) or within 0.3 m, within the detection range, and on a grid line through cells
// that do not block sight. An object inside a closed openable container (its parent receptacle
// is openable and closed) is never in view.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/runtime/view_geometry.h"
#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

// The simulated robot's camera and the success rule, by default what the searcher is told
// (runtime::SearcherOptions): the world and the robot's model of it start from one set of values.
struct SearchWorldOptions {
  double camera_height_m = runtime::SearchMapOptions{}.camera_height_m;  // objects taller than this block sight
  double fov_deg = runtime::SearchMapOptions{}.fov_deg;
  double success_distance_m = runtime::SearcherOptions{}.success_distance_m;  // Done within this of a target
};

// The rooms of a world of several (a home, home_world.h): which room each object and each cell
// is in, and the walls between them. A single floorplan has none: it is one room throughout.
struct WorldRooms {
  std::vector<std::string> types;  // each room's type ("kitchen", ...)
  std::vector<int> of_object;      // a room index per scene object (-1: none)
  std::vector<int> of_cell;        // a room index per grid cell, row-major (-1: corridor, doors, walls)
  std::vector<char> walls;         // per grid cell: a wall, which blocks sight (and is never free)
};

class SearchWorld {
 public:
  static constexpr double kFloorClearance_m = 0.3;

  // `reachable` is the floorplan's GetReachablePositions grid (runtime::load_thor_reachable).
  // `rooms`: for a world of several rooms; its vectors must match the scene and the grid
  // (gnnav::Error otherwise).
  SearchWorld(ThorScene scene, const runtime::OccupancyGrid& reachable, SearchWorldOptions options = {},
              WorldRooms rooms = {});

  const ThorScene& scene() const { return scene_; }
  // The floorplan's room type; "home" for a world of several rooms.
  const std::string& room_type() const { return room_type_; }
  // The room type an object stands in, and the one a cell is in ("" in a home's corridor): the
  // detector's rates follow the object's room, its false positives the robot's.
  const std::string& room_type_of_object(int object) const;
  const std::string& room_type_at(runtime::Cell c) const;
  const WorldRooms& rooms() const { return rooms_; }
  // The walls as a blocking layer over grid() (empty for a single room), for a robot's map.
  const std::vector<char>& walls() const { return rooms_.walls; }
  const runtime::OccupancyGrid& grid() const { return view_.grid(); }  // free: the robot may stand there
  const SearchWorldOptions& options() const { return options_; }
  // What the camera sees, by the truth of the scene: every object's box (view_geometry.h).
  const runtime::ViewGeometry& view() const { return view_; }
  bool blocks_sight(runtime::Cell c) const { return view_.blocks_sight(c); }
  // Object index -> its cell, its (x, z), and whether it can be seen at all.
  runtime::Cell cell_of(int object) const { return cells_[static_cast<size_t>(object)]; }
  std::array<double, 2> xz(int object) const;
  bool hidden(int object) const { return hidden_[static_cast<size_t>(object)] != 0; }
  // Whether what the object holds is hidden: it is openable and closed (the robot cannot open).
  bool closed(int object) const {
    const ThorObject& o = scene_.objects[static_cast<size_t>(object)];
    return o.openable && !o.is_open;
  }

  // The pose after an action (the same pose if a move is blocked).
  runtime::Pose step(const runtime::Pose& pose, runtime::Action action) const;
  // Metres the robot moves between two poses one action apart (0 for a rotation or a blocked move).
  double move_length(const runtime::Pose& from, const runtime::Pose& to) const;

  // Whether the point is in the robot's view from the pose, within range_m (line of sight to
  // the point's cell; the field of view as in the header).
  bool in_view(const runtime::Pose& pose, std::array<double, 2> xz, double range_m) const {
    return view_.in_view(pose, xz, range_m);
  }
  bool line_of_sight(runtime::Cell from, runtime::Cell to) const { return view_.line_of_sight(from, to); }
  double distance(const runtime::Pose& pose, std::array<double, 2> xz) const { return view_.distance(pose, xz); }

  // The objects of a type, in scene order.
  std::vector<int> objects_of_type(const std::string& type) const;
  // The success rule every method is scored by (COS-POMDP's published success()): an instance
  // of `type` that is not hidden is within the success distance, inside the field of view and
  // in line of sight (in_view). Ground truth, not the detector's draw for that step.
  bool success_at(const runtime::Pose& pose, const std::string& type) const;
  // The shortest path (metres) from `start` to a free cell within the success distance of one of
  // `objects` with line of sight to it (the robot may then turn to face it), or nullopt if no
  // such cell is reachable. Moves as step() allows them.
  std::optional<double> shortest_path_m(runtime::Cell start, const std::vector<int>& objects) const;

 private:
  ThorScene scene_;
  std::string room_type_;
  SearchWorldOptions options_;
  WorldRooms rooms_;
  runtime::ViewGeometry view_;
  std::vector<runtime::Cell> cells_;
  std::vector<char> hidden_;
};

}  // namespace gnnav::sim
