#pragma once
// A 2D occupancy grid of the floor, the map the planner searches.
//
// Axes. The grid lies in the world's horizontal plane, which AI2-THOR calls x-z (y is up) and
// ROS calls x-y (load_ros_map stores ROS y as z). A cell is (col, row): the column grows with
// world x and the row grows with world z. Cell (0, 0) is the one whose lower corner is
// (origin_x, origin_z); cell (c, r) covers [origin_x + c*res, origin_x + (c+1)*res) in x and
// the same in z, and its centre is where the robot stands when it is "in" that cell. Pictures
// (write_grid_png) draw row 0 at the bottom so the image looks like the floor seen from above
// with x to the right and z up.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace gnnav::runtime {

// The values are the ones the brief and the file formats use: 0 free, 1 occupied, 2 unknown.
enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct Cell {
  int col = 0;
  int row = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

class OccupancyGrid {
 public:
  // Grids larger than this are refused (a 1 km x 1 km floor at 0.05 m is 400 M cells, far
  // beyond any house); it keeps a corrupt map from allocating gigabytes.
  static constexpr std::int64_t kMaxCells = 100'000'000;

  OccupancyGrid() = default;
  // Throws gnnav::Error if resolution is not a positive finite number, the origin is not
  // finite, a size is negative or width*height exceeds kMaxCells.
  OccupancyGrid(double origin_x, double origin_z, double resolution, int width, int height,
                CellState fill = CellState::kUnknown);

  double origin_x() const { return origin_x_; }
  double origin_z() const { return origin_z_; }
  double resolution() const { return resolution_; }  // metres per cell edge
  int width() const { return width_; }               // columns (x)
  int height() const { return height_; }             // rows (z)

  bool contains(Cell c) const { return c.col >= 0 && c.row >= 0 && c.col < width_ && c.row < height_; }
  // Cells outside the grid read as unknown: nothing is known about them, and the planner must
  // not step there.
  CellState at(Cell c) const;
  // Throws gnnav::Error if c is outside the grid.
  void set(Cell c, CellState s);
  bool free(Cell c) const { return at(c) == CellState::kFree; }
  std::size_t count(CellState s) const;
  // Row-major, row 0 first; index = row * width + col.
  const std::vector<CellState>& cells() const { return cells_; }

  // The cell containing world point (x, z) (floor division, so points on a boundary belong to
  // the cell above/right). The result may lie outside the grid; check contains().
  Cell world_to_cell(double x, double z) const;
  // The centre of a cell in world coordinates {x, z}; defined for any cell, in or out.
  std::array<double, 2> cell_center(Cell c) const;

  // A new grid in which every cell whose centre lies within radius_m of the centre of an
  // occupied or unknown cell (or of a cell beyond the edge) is occupied, so a point robot
  // planning on it keeps a body of that radius clear of obstacles. Unknown cells become
  // occupied too, so the result has only free and occupied cells. Throws gnnav::Error for a
  // negative or non-finite radius. Cost: O(boundary cells * (radius/resolution)^2).
  OccupancyGrid inflate(double radius_m) const;

 private:
  double origin_x_ = 0;
  double origin_z_ = 0;
  double resolution_ = 1;
  int width_ = 0;
  int height_ = 0;
  std::vector<CellState> cells_;
};

// A grid from AI2-THOR's GetReachablePositions: each point is the centre of a free cell of
// size grid_size, everything else is occupied (THOR reports where the agent can stand, not what
// is in the way, so "not reachable" is as good as an obstacle). margin_cells rings of occupied
// cells surround the points so inflation and line-of-sight never fall off the edge. Points are
// snapped to the nearest lattice node of the first point's lattice. Throws gnnav::Error for an
// empty list, a non-finite point, grid_size <= 0, a negative margin or a grid over kMaxCells.
OccupancyGrid from_reachable_positions(const std::vector<std::array<double, 2>>& xz, double grid_size,
                                       int margin_cells = 2);

// Reads {"grid_size": 0.25, "reachable_xz": [[x, z], ...], ...} (other members are ignored)
// and calls from_reachable_positions. Throws gnnav::Error naming the file, and the byte offset
// for malformed JSON or a wrongly typed member.
OccupancyGrid load_thor_reachable(const std::filesystem::path& path, int margin_cells = 2);

}  // namespace gnnav::runtime
