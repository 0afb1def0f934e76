#include "gnnav/runtime/view_geometry.h"

#include <cmath>
#include <numbers>
#include <string>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

ViewGeometry::ViewGeometry(OccupancyGrid grid, std::vector<char> blocking, double fov_deg)
    : grid_(std::move(grid)), blocking_(std::move(blocking)), fov_deg_(fov_deg) {
  const size_t cells = static_cast<size_t>(grid_.width()) * static_cast<size_t>(grid_.height());
  if (blocking_.empty()) blocking_.assign(cells, 0);
  if (blocking_.size() != cells)
    throw Error("view geometry: " + std::to_string(blocking_.size()) + " sight flags for a grid of " +
                std::to_string(cells) + " cells");
  if (!(fov_deg_ > 0 && fov_deg_ <= 360)) throw Error("view geometry: the field of view must be in (0, 360] degrees");
}

std::vector<char> ViewGeometry::cells_under_tall(const OccupancyGrid& grid, const std::vector<FloorBox>& boxes,
                                                 double camera_height_m) {
  std::vector<char> out(static_cast<size_t>(grid.width()) * static_cast<size_t>(grid.height()), 0);
  for (const FloorBox& b : boxes)
    if (b.bottom < camera_height_m && b.top > camera_height_m)
      for_cells_under(grid, b, [&](Cell c) {
        out[static_cast<size_t>(c.row) * static_cast<size_t>(grid.width()) + static_cast<size_t>(c.col)] = 1;
      });
  return out;
}

bool ViewGeometry::blocks_sight(Cell c) const {
  if (!grid_.contains(c)) return false;  // beyond the grid: nothing is known to stand there
  return blocking_[static_cast<size_t>(c.row) * static_cast<size_t>(grid_.width()) + static_cast<size_t>(c.col)] != 0;
}

bool ViewGeometry::line_of_sight(Cell from, Cell to) const {
  // Integer Bresenham between the two cells; neither end is checked.
  int x = from.col, y = from.row;
  const int dx = std::abs(to.col - x), dy = -std::abs(to.row - y);
  const int sx = x < to.col ? 1 : -1, sy = y < to.row ? 1 : -1;
  int err = dx + dy;
  while (!(x == to.col && y == to.row)) {
    if (!(x == from.col && y == from.row) && blocks_sight({x, y})) return false;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x += sx;
    if (e2 <= dx) err += dx, y += sy;
  }
  return true;
}

double ViewGeometry::distance(const Pose& pose, std::array<double, 2> p) const {
  const auto c = grid_.cell_center(pose.cell);
  return std::hypot(p[0] - c[0], p[1] - c[1]);
}

bool ViewGeometry::in_field_of_view(const Pose& pose, std::array<double, 2> p) const {
  return within_field_of_view(pose, p, distance(pose, p));
}

// `d` is distance(pose, p).
bool ViewGeometry::within_field_of_view(const Pose& pose, std::array<double, 2> p, double d) const {
  if (d <= kNear_m) return true;
  const auto c = grid_.cell_center(pose.cell);
  double diff = std::atan2(p[1] - c[1], p[0] - c[0]) - pose.heading * std::numbers::pi / 4;
  while (diff > std::numbers::pi) diff -= 2 * std::numbers::pi;
  while (diff < -std::numbers::pi) diff += 2 * std::numbers::pi;
  return std::abs(diff) <= fov_deg_ * std::numbers::pi / 360 + 1e-9;
}

bool ViewGeometry::in_view(const Pose& pose, std::array<double, 2> p, double range_m) const {
  // A point outside the square around the range is out of it: hypot(dx, dz) >= max(|dx|, |dz|)
  // for glibc's hypot too (within an ulp of the true value, which is at least the larger side,
  // a double), so the answer is the one the distance gives, without its square root. The
  // simulator and the baselines ask this of every cell of a home at every step.
  const auto c = grid_.cell_center(pose.cell);
  if (std::abs(p[0] - c[0]) > range_m || std::abs(p[1] - c[1]) > range_m) return false;
  const double d = distance(pose, p);
  if (d > range_m) return false;
  if (!within_field_of_view(pose, p, d)) return false;
  return line_of_sight(pose.cell, grid_.world_to_cell(p[0], p[1]));
}

}  // namespace gnnav::runtime
