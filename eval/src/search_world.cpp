#include "gnnav/eval/search_world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "gnnav/common/error.h"
#include "gnnav/eval/thor_links.h"

namespace gnnav::eval {
namespace {

// Calls fn(cell) for every cell of `grid` whose centre lies inside the object's box (x, z).
template <class F>
void for_cells_under(const runtime::OccupancyGrid& grid, const ThorObject& o, F&& fn) {
  const double x0 = o.box_center.x() - o.box_size.x() / 2, x1 = o.box_center.x() + o.box_size.x() / 2;
  const double z0 = o.box_center.z() - o.box_size.z() / 2, z1 = o.box_center.z() + o.box_size.z() / 2;
  const runtime::Cell lo = grid.world_to_cell(x0, z0), hi = grid.world_to_cell(x1, z1);
  for (int row = std::max(lo.row, 0); row <= std::min(hi.row, grid.height() - 1); ++row)
    for (int col = std::max(lo.col, 0); col <= std::min(hi.col, grid.width() - 1); ++col) {
      const auto c = grid.cell_center({col, row});
      if (c[0] >= x0 && c[0] <= x1 && c[1] >= z0 && c[1] <= z1) fn(runtime::Cell{col, row});
    }
}

}  // namespace

SearchWorld::SearchWorld(ThorScene scene, const runtime::OccupancyGrid& reachable, SearchWorldOptions options)
    : scene_(std::move(scene)), room_type_(room_type_of(scene_.name)), options_(options), grid_(reachable) {
  if (grid_.width() == 0 || grid_.height() == 0) throw Error(scene_.name + ": the reachable grid is empty");
  blocking_.assign(static_cast<size_t>(grid_.width()) * static_cast<size_t>(grid_.height()), 0);
  for (const auto& o : scene_.objects) {
    if (o.type == "Floor") continue;  // structure: its box is the whole room
    const double bottom = o.box_center.y() - o.box_size.y() / 2, top = o.box_center.y() + o.box_size.y() / 2;
    if (!o.pickupable && bottom < kFloorClearance_m)
      for_cells_under(grid_, o, [&](runtime::Cell c) {
        if (grid_.free(c)) grid_.set(c, runtime::CellState::kOccupied);
      });
    if (bottom < options_.camera_height_m && top > options_.camera_height_m)
      for_cells_under(grid_, o, [&](runtime::Cell c) {
        blocking_[static_cast<size_t>(c.row) * static_cast<size_t>(grid_.width()) + static_cast<size_t>(c.col)] = 1;
      });
  }
  cells_.reserve(scene_.objects.size());
  hidden_.assign(scene_.objects.size(), 0);
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    cells_.push_back(grid_.world_to_cell(o.position.x(), o.position.z()));
    for (const auto& pid : o.parents) {
      const int p = scene_.find(pid);
      if (p >= 0 && closed(p)) hidden_[i] = 1;
    }
  }
}

bool SearchWorld::blocks_sight(runtime::Cell c) const {
  if (!grid_.contains(c)) return false;  // beyond the grid: nothing is known to stand there
  return blocking_[static_cast<size_t>(c.row) * static_cast<size_t>(grid_.width()) + static_cast<size_t>(c.col)] != 0;
}

std::array<double, 2> SearchWorld::xz(int object) const {
  const auto& p = scene_.objects[static_cast<size_t>(object)].position;
  return {p.x(), p.z()};
}

runtime::Pose SearchWorld::step(const runtime::Pose& pose, runtime::Action action) const {
  runtime::Pose next = pose;
  switch (action) {
    case runtime::Action::kRotateLeft: next.heading = (pose.heading + 1) % runtime::kNumHeadings; return next;
    case runtime::Action::kRotateRight:
      next.heading = (pose.heading + runtime::kNumHeadings - 1) % runtime::kNumHeadings;
      return next;
    case runtime::Action::kMoveAhead: break;
  }
  const auto [dc, dr] = runtime::heading_step(pose.heading);
  const runtime::Cell to{pose.cell.col + dc, pose.cell.row + dr};
  if (!grid_.free(to)) return pose;
  if (dc != 0 && dr != 0 &&
      (!grid_.free({pose.cell.col + dc, pose.cell.row}) || !grid_.free({pose.cell.col, pose.cell.row + dr})))
    return pose;
  next.cell = to;
  return next;
}

double SearchWorld::move_length(const runtime::Pose& from, const runtime::Pose& to) const {
  const int dc = std::abs(to.cell.col - from.cell.col), dr = std::abs(to.cell.row - from.cell.row);
  return grid_.resolution() * std::sqrt(static_cast<double>(dc * dc + dr * dr));
}

bool SearchWorld::line_of_sight(runtime::Cell from, runtime::Cell to) const {
  // Integer Bresenham between the two cells; neither end is checked (the robot stands on one,
  // the object on the other).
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

double SearchWorld::distance(const runtime::Pose& pose, std::array<double, 2> p) const {
  const auto c = grid_.cell_center(pose.cell);
  return std::hypot(p[0] - c[0], p[1] - c[1]);
}

bool SearchWorld::in_view(const runtime::Pose& pose, std::array<double, 2> p, double range_m) const {
  const auto c = grid_.cell_center(pose.cell);
  const double dx = p[0] - c[0], dz = p[1] - c[1], d = std::hypot(dx, dz);
  if (d > range_m) return false;
  if (d > 0.3) {
    double diff = std::atan2(dz, dx) - pose.heading * std::numbers::pi / 4;
    while (diff > std::numbers::pi) diff -= 2 * std::numbers::pi;
    while (diff < -std::numbers::pi) diff += 2 * std::numbers::pi;
    if (std::abs(diff) > options_.fov_deg * std::numbers::pi / 360 + 1e-9) return false;
  }
  return line_of_sight(pose.cell, grid_.world_to_cell(p[0], p[1]));
}

std::vector<int> SearchWorld::objects_of_type(const std::string& type) const {
  std::vector<int> out;
  for (size_t i = 0; i < scene_.objects.size(); ++i)
    if (scene_.objects[i].type == type) out.push_back(static_cast<int>(i));
  return out;
}

bool SearchWorld::success_at(const runtime::Pose& pose, const std::string& type) const {
  for (int o : objects_of_type(type))
    if (!hidden(o) && in_view(pose, xz(o), options_.success_distance_m)) return true;
  return false;
}

std::optional<double> SearchWorld::shortest_path_m(runtime::Cell start, const std::vector<int>& objects) const {
  if (!grid_.free(start)) return std::nullopt;
  const int w = grid_.width(), h = grid_.height();
  auto goal = [&](runtime::Cell c) {
    const auto cc = grid_.cell_center(c);
    for (int o : objects) {
      if (hidden(o)) continue;
      const auto p = xz(o);
      if (std::hypot(p[0] - cc[0], p[1] - cc[1]) <= options_.success_distance_m && line_of_sight(c, cell_of(o)))
        return true;
    }
    return false;
  };
  std::vector<double> dist(static_cast<size_t>(w) * static_cast<size_t>(h), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = start.row * w + start.col;
  dist[static_cast<size_t>(s)] = 0;
  open.push({0, s});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[static_cast<size_t>(i)]) continue;
    const runtime::Cell c{i % w, i / w};
    if (goal(c)) return d;
    for (int k = 0; k < runtime::kNumHeadings; ++k) {
      const runtime::Pose next = step({c, k}, runtime::Action::kMoveAhead);
      if (next.cell == c) continue;
      const int j = next.cell.row * w + next.cell.col;
      const double nd = d + move_length({c, k}, next);
      if (nd < dist[static_cast<size_t>(j)]) {
        dist[static_cast<size_t>(j)] = nd;
        open.push({nd, j});
      }
    }
  }
  return std::nullopt;
}

}  // namespace gnnav::eval
