#include "gnnav/sim/search_world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "gnnav/common/error.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::sim {
namespace {

runtime::FloorBox box_of(const ThorObject& o) {
  return {o.box_center.x() - o.box_size.x() / 2, o.box_center.x() + o.box_size.x() / 2,
          o.box_center.z() - o.box_size.z() / 2, o.box_center.z() + o.box_size.z() / 2,
          o.box_center.y() - o.box_size.y() / 2, o.box_center.y() + o.box_size.y() / 2};
}

void check_rooms(const std::string& name, const WorldRooms& r, size_t objects, size_t cells) {
  if (r.types.empty()) return;
  if (r.of_object.size() != objects || r.of_cell.size() != cells || r.walls.size() != cells)
    throw Error(name + ": the rooms do not match the scene's objects and the grid's cells");
  const int n = static_cast<int>(r.types.size());
  for (int i : r.of_object)
    if (i < -1 || i >= n) throw Error(name + ": an object's room index is out of range");
  for (int i : r.of_cell)
    if (i < -1 || i >= n) throw Error(name + ": a cell's room index is out of range");
}

}  // namespace

SearchWorld::SearchWorld(ThorScene scene, const runtime::OccupancyGrid& reachable, SearchWorldOptions options,
                         WorldRooms rooms)
    : scene_(std::move(scene)), room_type_(room_type_of(scene_.name)), options_(options), rooms_(std::move(rooms)) {
  runtime::OccupancyGrid floor = reachable;
  if (floor.width() == 0 || floor.height() == 0) throw Error(scene_.name + ": the reachable grid is empty");
  check_rooms(scene_.name, rooms_, scene_.objects.size(), floor.cells().size());
  if (!rooms_.types.empty()) room_type_ = "home";
  std::vector<runtime::FloorBox> boxes;
  for (const auto& o : scene_.objects) {
    if (o.type == "Floor") continue;  // structure: its box is the whole room
    const runtime::FloorBox b = box_of(o);
    if (!o.pickupable && b.bottom < kFloorClearance_m)
      runtime::for_cells_under(floor, b, [&](runtime::Cell c) {
        if (floor.free(c)) floor.set(c, runtime::CellState::kOccupied);
      });
    boxes.push_back(b);
  }
  std::vector<char> blocking = runtime::ViewGeometry::cells_under_tall(floor, boxes, options_.camera_height_m);
  for (size_t i = 0; i < rooms_.walls.size(); ++i)
    if (rooms_.walls[i]) blocking[i] = 1;
  view_ = runtime::ViewGeometry(std::move(floor), std::move(blocking), options_.fov_deg);
  cells_.reserve(scene_.objects.size());
  hidden_.assign(scene_.objects.size(), 0);
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    cells_.push_back(grid().world_to_cell(o.position.x(), o.position.z()));
    for (const auto& pid : o.parents) {
      const int p = scene_.find(pid);
      if (p >= 0 && closed(p)) hidden_[i] = 1;
    }
  }
}

const std::string& SearchWorld::room_type_of_object(int object) const {
  if (rooms_.types.empty()) return room_type_;
  const int r = rooms_.of_object[static_cast<size_t>(object)];
  static const std::string none;
  return r >= 0 ? rooms_.types[static_cast<size_t>(r)] : none;
}

const std::string& SearchWorld::room_type_at(runtime::Cell c) const {
  static const std::string none;
  if (rooms_.types.empty()) return room_type_;
  if (!grid().contains(c)) return none;
  const int r =
      rooms_.of_cell[static_cast<size_t>(c.row) * static_cast<size_t>(grid().width()) + static_cast<size_t>(c.col)];
  return r >= 0 ? rooms_.types[static_cast<size_t>(r)] : none;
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
  if (!grid().free(to)) return pose;
  if (dc != 0 && dr != 0 &&
      (!grid().free({pose.cell.col + dc, pose.cell.row}) || !grid().free({pose.cell.col, pose.cell.row + dr})))
    return pose;
  next.cell = to;
  return next;
}

double SearchWorld::move_length(const runtime::Pose& from, const runtime::Pose& to) const {
  const int dc = std::abs(to.cell.col - from.cell.col), dr = std::abs(to.cell.row - from.cell.row);
  return grid().resolution() * std::sqrt(static_cast<double>(dc * dc + dr * dr));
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
  if (!grid().free(start)) return std::nullopt;
  const int w = grid().width(), h = grid().height();
  auto goal = [&](runtime::Cell c) {
    const auto cc = grid().cell_center(c);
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

}  // namespace gnnav::sim
