#include "gnnav/runtime/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"

namespace gnnav::runtime {

OccupancyGrid::OccupancyGrid(double origin_x, double origin_z, double resolution, int width, int height,
                             CellState fill) {
  if (!std::isfinite(resolution) || resolution <= 0) {
    throw Error("occupancy grid: resolution must be a positive number of metres, got " + std::to_string(resolution));
  }
  if (!std::isfinite(origin_x) || !std::isfinite(origin_z)) throw Error("occupancy grid: origin is not finite");
  if (width < 0 || height < 0) throw Error("occupancy grid: negative size");
  if (static_cast<std::int64_t>(width) * height > kMaxCells) {
    throw Error("occupancy grid: " + std::to_string(width) + " x " + std::to_string(height) +
                " cells exceeds the limit of " + std::to_string(kMaxCells));
  }
  origin_x_ = origin_x;
  origin_z_ = origin_z;
  resolution_ = resolution;
  width_ = width;
  height_ = height;
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CellState OccupancyGrid::at(Cell c) const {
  if (!contains(c)) return CellState::kUnknown;
  return cells_[static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.col)];
}

void OccupancyGrid::set(Cell c, CellState s) {
  if (!contains(c)) {
    throw Error("occupancy grid: cell (" + std::to_string(c.col) + ", " + std::to_string(c.row) + ") is outside the " +
                std::to_string(width_) + " x " + std::to_string(height_) + " grid");
  }
  cells_[static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.col)] = s;
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

Cell OccupancyGrid::world_to_cell(double x, double z) const {
  // Clamp before converting so a far-away or non-finite point gives an outside cell, not UB.
  auto to_index = [this](double v, double origin) {
    const double f = std::floor((v - origin) / resolution_);
    if (!(f > -1e9)) return std::numeric_limits<int>::min() / 2;
    if (f > 1e9) return std::numeric_limits<int>::max() / 2;
    return static_cast<int>(f);
  };
  return {to_index(x, origin_x_), to_index(z, origin_z_)};
}

std::array<double, 2> OccupancyGrid::cell_center(Cell c) const {
  return {origin_x_ + (c.col + 0.5) * resolution_, origin_z_ + (c.row + 0.5) * resolution_};
}

OccupancyGrid OccupancyGrid::inflate(double radius_m) const {
  if (!std::isfinite(radius_m) || radius_m < 0) {
    throw Error("occupancy grid: inflation radius must be a non-negative number of metres");
  }
  OccupancyGrid out = *this;
  for (auto& c : out.cells_) {
    if (c == CellState::kUnknown) c = CellState::kOccupied;
  }
  // The small slack keeps a radius of exactly k cells from losing the k-th ring to rounding.
  const double r_cells = radius_m / resolution_ + 1e-9;
  const int reach = static_cast<int>(std::floor(r_cells));
  if (reach == 0) return out;
  std::vector<Cell> disk;
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      if ((dc != 0 || dr != 0) && dc * dc + dr * dr <= r_cells * r_cells) disk.push_back({dc, dr});
    }
  }
  auto blocked = [this](int col, int row) { return at({col, row}) != CellState::kFree; };
  for (int row = -1; row <= height_; ++row) {
    for (int col = -1; col <= width_; ++col) {
      if (!blocked(col, row)) continue;
      // Only blocked cells next to a free one can change anything; interior ones are covered
      // by the boundary's disks. This keeps large maps with big obstacles cheap.
      bool boundary = false;
      for (int dr = -1; dr <= 1 && !boundary; ++dr) {
        for (int dc = -1; dc <= 1 && !boundary; ++dc)
          boundary = contains({col + dc, row + dr}) && !blocked(col + dc, row + dr);
      }
      if (!boundary) continue;
      for (const Cell& d : disk) {
        const Cell t{col + d.col, row + d.row};
        if (out.contains(t))
          out.cells_[static_cast<std::size_t>(t.row) * static_cast<std::size_t>(width_) +
                     static_cast<std::size_t>(t.col)] = CellState::kOccupied;
      }
    }
  }
  return out;
}

OccupancyGrid from_reachable_positions(const std::vector<std::array<double, 2>>& xz, double grid_size,
                                       int margin_cells) {
  if (!std::isfinite(grid_size) || grid_size <= 0) throw Error("reachable positions: grid_size must be positive");
  if (margin_cells < 0 || margin_cells > 1000) throw Error("reachable positions: margin_cells must be in [0, 1000]");
  if (xz.empty()) throw Error("reachable positions: the list is empty");
  double min_x = xz[0][0], max_x = xz[0][0], min_z = xz[0][1], max_z = xz[0][1];
  for (const auto& p : xz) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw Error("reachable positions: a point is not finite");
    min_x = std::min(min_x, p[0]);
    max_x = std::max(max_x, p[0]);
    min_z = std::min(min_z, p[1]);
    max_z = std::max(max_z, p[1]);
  }
  const double span = std::max(max_x - min_x, max_z - min_z) / grid_size;
  if (span > 1e6) throw Error("reachable positions: the points span too many cells");
  const int width = static_cast<int>(std::lround((max_x - min_x) / grid_size)) + 1 + 2 * margin_cells;
  const int height = static_cast<int>(std::lround((max_z - min_z) / grid_size)) + 1 + 2 * margin_cells;
  // The lowest point's cell centre sits margin_cells cells in from the corner.
  OccupancyGrid grid(min_x - (margin_cells + 0.5) * grid_size, min_z - (margin_cells + 0.5) * grid_size, grid_size,
                     width, height, CellState::kOccupied);
  for (const auto& p : xz) {
    const Cell c{static_cast<int>(std::lround((p[0] - min_x) / grid_size)) + margin_cells,
                 static_cast<int>(std::lround((p[1] - min_z) / grid_size)) + margin_cells};
    grid.set(c, CellState::kFree);
  }
  return grid;
}

OccupancyGrid load_thor_reachable(const std::filesystem::path& path, int margin_cells) {
  const std::string name = path.string();
  const JsonValue doc = JsonValue::parse(read_whole_file(path), name);
  auto fail = [&name](const JsonValue& at, const std::string& what) {
    return Error(name + ": byte " + std::to_string(at.offset()) + ": " + what);
  };
  if (!doc.is(JsonValue::Type::kObject)) throw fail(doc, "expected an object with grid_size and reachable_xz");
  const JsonValue* gs = doc.find("grid_size");
  if (gs == nullptr) throw Error(name + ": missing \"grid_size\"");
  if (!gs->is(JsonValue::Type::kNumber) || !(gs->number() > 0)) throw fail(*gs, "grid_size must be a positive number");
  const JsonValue* pts = doc.find("reachable_xz");
  if (pts == nullptr) throw Error(name + ": missing \"reachable_xz\"");
  if (!pts->is(JsonValue::Type::kArray)) throw fail(*pts, "reachable_xz must be an array of [x, z] pairs");
  std::vector<std::array<double, 2>> xz;
  xz.reserve(pts->array().size());
  for (std::size_t i = 0; i < pts->array().size(); ++i) {
    const JsonValue& p = pts->array()[i];
    if (!p.is(JsonValue::Type::kArray) || p.array().size() != 2 || !p.array()[0].is(JsonValue::Type::kNumber) ||
        !p.array()[1].is(JsonValue::Type::kNumber)) {
      throw fail(p, "reachable_xz[" + std::to_string(i) + "] must be [x, z] with two numbers");
    }
    xz.push_back({p.array()[0].number(), p.array()[1].number()});
  }
  if (xz.empty()) throw fail(*pts, "reachable_xz is empty");
  try {
    return from_reachable_positions(xz, gs->number(), margin_cells);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
}

}  // namespace gnnav::runtime
