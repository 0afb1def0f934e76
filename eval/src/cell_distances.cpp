#include "gnnav/eval/cell_distances.h"

#include <cmath>
#include <cstdlib>

namespace gnnav::eval {

CellDistances::CellDistances(const runtime::OccupancyGrid& g) : width_(g.width()) {
  table_.resize(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()));
  for (int dr = 0; dr < g.height(); ++dr)
    for (int dc = 0; dc < g.width(); ++dc)
      table_[static_cast<size_t>(dr) * static_cast<size_t>(width_) + static_cast<size_t>(dc)] = std::hypot(dc, dr);
}

double CellDistances::operator()(runtime::Cell a, runtime::Cell b) const {
  const int dc = std::abs(a.col - b.col), dr = std::abs(a.row - b.row);
  const size_t at = static_cast<size_t>(dr) * static_cast<size_t>(width_) + static_cast<size_t>(dc);
  if (dc >= width_ || at >= table_.size()) return std::hypot(dc, dr);  // a cell off the grid
  return table_[at];
}

}  // namespace gnnav::eval
