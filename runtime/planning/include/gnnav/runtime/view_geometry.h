#pragma once
// What a camera on the robot can see from a pose, on the floor grid: one rule shared by the
// simulator (its ground truth, sim/search_world.h) and the searcher (its own model of the same,
// from what it knows of the home).
//
// A point (x, z) is in view from a pose when
//   - it is within `range_m` of the centre of the robot's cell,
//   - it lies within half the field of view of the heading, or within kNear_m of the robot (the
//     camera sees what is right at the robot whichever way it faces), and
//   - the cells on the Bresenham line from the robot's cell to the point's cell do not block
//     sight (both ends excluded: the robot stands on one, the object is on the other).
// A cell blocks sight when something taller than the camera stands on it: fridges, tall
// cabinets, shelving units, walls. Counters, tables and beds do not; the camera looks over them.
#include <array>
#include <vector>

#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::runtime {

// An axis-aligned box on the floor plane: x and z extents, and the heights of its bottom and top.
struct FloorBox {
  double x0 = 0, x1 = 0, z0 = 0, z1 = 0;
  double bottom = 0, top = 0;
};

class ViewGeometry {
 public:
  static constexpr double kNear_m = 0.3;

  ViewGeometry() = default;
  // `blocking`: one flag per cell of `grid`, row-major (empty: nothing blocks sight).
  // Throws gnnav::Error when its size is not the grid's or the field of view is not in (0, 360].
  ViewGeometry(OccupancyGrid grid, std::vector<char> blocking, double fov_deg = 90);
  // The cells under the boxes that rise through `camera_height_m` (bottom below, top above).
  static std::vector<char> cells_under_tall(const OccupancyGrid& grid, const std::vector<FloorBox>& boxes,
                                            double camera_height_m);

  const OccupancyGrid& grid() const { return grid_; }
  double fov_deg() const { return fov_deg_; }
  bool blocks_sight(Cell c) const;
  bool line_of_sight(Cell from, Cell to) const;
  double distance(const Pose& pose, std::array<double, 2> xz) const;
  // The rule of the header.
  bool in_view(const Pose& pose, std::array<double, 2> xz, double range_m) const;
  // Only the field-of-view part of the rule (no range, no line of sight).
  bool in_field_of_view(const Pose& pose, std::array<double, 2> xz) const;

 private:
  bool within_field_of_view(const Pose& pose, std::array<double, 2> xz, double distance) const;

  OccupancyGrid grid_;
  std::vector<char> blocking_;
  double fov_deg_ = 90;
};

// Calls fn(cell) for every cell of `grid` whose centre lies inside the box's x-z footprint.
template <class F>
void for_cells_under(const OccupancyGrid& grid, const FloorBox& b, F&& fn) {
  const Cell lo = grid.world_to_cell(b.x0, b.z0), hi = grid.world_to_cell(b.x1, b.z1);
  for (int row = lo.row < 0 ? 0 : lo.row; row <= hi.row && row < grid.height(); ++row)
    for (int col = lo.col < 0 ? 0 : lo.col; col <= hi.col && col < grid.width(); ++col) {
      const auto c = grid.cell_center({col, row});
      if (c[0] >= b.x0 && c[0] <= b.x1 && c[1] >= b.z0 && c[1] <= b.z1) fn(Cell{col, row});
    }
}

}  // namespace gnnav::runtime
