#pragma once
// The distance in cells between two cells of a grid, std::hypot(dc, dr), from a table made once.
// The baselines' maps ask it of every place, viewpoint and belief cell at every step, and the
// square root was a tenth of their time. hypot takes |dc| and |dr| first, so one entry per
// (|dc|, |dr|) holds every pair's value: the answers are hypot's, bit for bit.
#include <vector>

#include "gnnav/runtime/occupancy_grid.h"

namespace gnnav::eval {

class CellDistances {
 public:
  explicit CellDistances(const runtime::OccupancyGrid& grid);
  double operator()(runtime::Cell a, runtime::Cell b) const;

 private:
  int width_;
  std::vector<double> table_;  // [|dr| * width + |dc|]
};

}  // namespace gnnav::eval
