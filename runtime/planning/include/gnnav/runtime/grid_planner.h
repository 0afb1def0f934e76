#pragma once
// A* over the robot's discrete poses on an OccupancyGrid, with AI2-THOR's action set.
//
// Pose and headings. A pose is a cell and one of 8 headings. Heading k points along
// (cos(k*45 deg), sin(k*45 deg)) in world (x, z), i.e. in cell steps:
//   0 = +col (+x), 1 = +col+row, 2 = +row (+z), 3 = -col+row, 4 = -col, 5 = -col-row,
//   6 = -row (-z), 7 = +col-row.
// Headings grow counter-clockwise when the floor is drawn with x to the right and z up (as
// write_grid_png draws it), which is also ROS's yaw for a ROS map (yaw = 45k degrees).
// AI2-THOR's agent rotation.y is clockwise from +z, so rotation.y = (90 - 45k) mod 360; see
// thor_rotation_y(). RotateLeft turns counter-clockwise (k + 1), RotateRight clockwise (k - 1).
//
// Moves. MoveAhead goes one cell along the heading. A diagonal step covers sqrt(2) cells of
// distance but is still one action: like AI2-THOR, whose MoveAhead is one 0.25 m action
// whatever the heading, we minimise the number of actions the robot executes (what SPL-style
// metrics and the episode step limit count), so diagonal_move_cost defaults to 1. Set it to
// sqrt(2) to minimise travelled distance instead. A diagonal step is allowed only if both
// cells it cuts past are free, so the robot never clips a wall corner.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {

inline constexpr int kNumHeadings = 8;

struct Pose {
  Cell cell;
  int heading = 0;  // 0..7, see the header comment
  friend bool operator==(const Pose&, const Pose&) = default;
};

enum class Action : std::uint8_t { kMoveAhead, kRotateLeft, kRotateRight };
const char* action_name(Action a);  // "MoveAhead", "RotateLeft", "RotateRight" (AI2-THOR's names)

// The cell step {dcol, drow} of heading k (k taken mod 8).
std::array<int, 2> heading_step(int heading);
// AI2-THOR's agent rotation.y in degrees [0, 360) for heading k.
double thor_rotation_y(int heading);
// The heading closest to the direction from `from` to `to` (world x, z); 0 if they coincide.
int heading_towards(std::array<double, 2> from, std::array<double, 2> to);

struct PlannerOptions {
  // Bound on A* node expansions, so a call on a huge map or with an unreachable goal takes
  // bounded time (each expansion is O(1) plus the heuristic). 2 M covers a 250 x 250 cell
  // map (60 m at 0.25 m) with all 8 headings; beyond it the result is kBudgetExhausted.
  int max_expansions = 2'000'000;
  // Cost of a MoveAhead along headings 0, 2, 4, 6 and along the diagonals; see the header
  // comment for why both are 1 by default.
  double straight_move_cost = 1.0;
  double diagonal_move_cost = 1.0;
  // Cost of a RotateLeft or RotateRight (45 degrees); 1 counts it as one action, as THOR does.
  double rotation_cost = 1.0;
};

struct PlanResult {
  enum class Status {
    kFound,
    kInvalidStart,     // start outside the grid, not free, or heading not in 0..7
    kNoGoal,           // empty goal set, or no goal pose on a free cell
    kNoPath,           // every pose reachable from the start was explored; none is a goal
    kBudgetExhausted,  // max_expansions reached first (the goal may still be reachable)
    kInvalidOptions,
  };
  Status status = Status::kNoPath;
  std::string reason;           // empty when found; otherwise a sentence for the log
  std::vector<Action> actions;  // start to goal
  std::vector<Pose> states;     // actions.size() + 1 poses: start, then after each action
  double cost = 0;              // sum of action costs
  int expansions = 0;           // A* nodes expanded (for profiling and budget tuning)
  bool found() const { return status == Status::kFound; }
};

struct ViewpointOptions {
  // A viewpoint's cell centre is at most this far from the object (metres). 1.0 m is the
  // success distance of the AI2-THOR (RoboTHOR) ObjectNav task: standing closer than that and
  // seeing the object counts as finding it.
  double max_distance_m = 1.0;
  // Require a Bresenham line on the grid from the viewpoint cell to the object's cell through
  // free cells only (the object's own cell may be anything). Off, walls do not hide objects.
  bool require_line_of_sight = true;
};

// Free cells within options.max_distance_m of object_xz (world x, z), each with the heading
// that best faces the object, nearest first (ties by row, then column). The object's own cell
// is never a viewpoint. Pass the same (usually inflated) grid the planner uses so every
// viewpoint can be reached; line of sight is checked on that grid too, which is conservative.
// Work is bounded by the square of side 2*max_distance around the object; throws gnnav::Error
// for a negative, non-finite or over-large (> 1000 cells) distance.
std::vector<Pose> viewpoints(const OccupancyGrid& grid, std::array<double, 2> object_xz,
                             const ViewpointOptions& options = {});

// True if every cell on the Bresenham line from `from` to `to`, excluding both ends, is free.
bool line_of_sight(const OccupancyGrid& grid, Cell from, Cell to);

class GridPlanner {
 public:
  // Keeps a reference to the grid: it must outlive the planner and not change under it.
  explicit GridPlanner(const OccupancyGrid& grid, PlannerOptions options = {});

  // Cheapest action sequence from start to a pose satisfying `goal`. With no other knowledge
  // of the goal the heuristic is 0 (Dijkstra order), so give a goal set when you have one.
  PlanResult plan(const Pose& start, const std::function<bool(const Pose&)>& goal) const;
  // Cheapest action sequence to any pose in `goals` (cell and heading must both match).
  // Heuristic: for each goal, the fewest moves to cover the cell distance (octile-style, see
  // grid_planner.cpp) plus the rotations needed between the two headings; the minimum over
  // goals. Both parts are lower bounds, so it is admissible and the plan optimal.
  PlanResult plan(const Pose& start, const std::vector<Pose>& goals) const;
  // Plans to the nearest-in-actions viewpoint of the object (see viewpoints()); kNoGoal with a
  // reason if the object has no viewpoint.
  PlanResult plan_to_viewpoint(const Pose& start, std::array<double, 2> object_xz,
                               const ViewpointOptions& options = {}) const;

  const OccupancyGrid& grid() const { return grid_; }
  const PlannerOptions& options() const { return options_; }

 private:
  PlanResult search(const Pose& start, const std::function<bool(const Pose&)>& goal,
                    const std::function<double(const Pose&)>& heuristic) const;

  const OccupancyGrid& grid_;
  PlannerOptions options_;
};

}  // namespace gnnav::runtime
