#include "gnnav/runtime/search_map.h"

#include <algorithm>
#include <cmath>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

void SearchMapOptions::validate() const {
  if (!(camera_height_m > 0) || !std::isfinite(camera_height_m))
    throw Error("search map options: camera_height_m must be a positive number of metres");
  if (!(fov_deg > 0 && fov_deg <= 360)) throw Error("search map options: fov_deg must be in (0, 360]");
  if (!(view_margin_m >= 0 && view_margin_m <= 10)) throw Error("search map options: view_margin_m must be in [0, 10]");
  if (max_surface_points < 1 || max_surface_points > 255)
    throw Error("search map options: max_surface_points must be in [1, 255]");
}

FloorBox floor_box(const Eigen::Vector3f& p, const std::optional<Box3>& box) {
  if (box) return {box->min.x(), box->max.x(), box->min.z(), box->max.z(), box->min.y(), box->max.y()};
  return {p.x() - 0.125, p.x() + 0.125, p.z() - 0.125, p.z() + 0.125, p.y() - 0.05, p.y() + 0.05};
}

namespace {

size_t cell_index(const OccupancyGrid& g, Cell c) {
  return static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col);
}

// The header's surface points: the top of low furniture, the faces of tall furniture.
std::vector<std::array<double, 2>> surface_points(const OccupancyGrid& grid, const FloorBox& box,
                                                  const Eigen::Vector3f& centre, const SearchMapOptions& o) {
  std::vector<Cell> under;
  for_cells_under(grid, box, [&](Cell c) { under.push_back(c); });
  const bool tall = box.bottom < o.camera_height_m && box.top > o.camera_height_m;
  auto inside = [&](Cell c) { return std::find(under.begin(), under.end(), c) != under.end(); };
  std::vector<std::array<double, 2>> all;
  for (const Cell& c : under) {
    const bool edge = !inside({c.col + 1, c.row}) || !inside({c.col - 1, c.row}) || !inside({c.col, c.row + 1}) ||
                      !inside({c.col, c.row - 1});
    if (!tall || edge) all.push_back(grid.cell_center(c));
  }
  if (all.empty()) return {{centre.x(), centre.z()}};
  const size_t n = std::min(all.size(), static_cast<size_t>(o.max_surface_points));
  std::vector<std::array<double, 2>> out;
  for (size_t i = 0; i < n; ++i) out.push_back(all[i * all.size() / n]);
  return out;
}

// For one free cell: the heading that sees the most of the area, if it sees any of it.
std::optional<AreaViewpoint> best_heading(const ViewGeometry& view, Cell cell, const SearchArea& area,
                                          const DetectorRates& rates, double reach) {
  std::vector<uint8_t> visible;  // points within reach with line of sight (whatever the heading)
  std::vector<float> chance;
  for (size_t i = 0; i < area.points.size(); ++i) {
    const auto& p = area.points[i];
    const double d = view.distance({cell, 0}, p);
    if (d > reach || !view.line_of_sight(cell, view.grid().world_to_cell(p[0], p[1]))) continue;
    visible.push_back(static_cast<uint8_t>(i));
    chance.push_back(static_cast<float>(rates.detection_probability(d)));
  }
  if (visible.empty()) return std::nullopt;
  AreaViewpoint best;
  double best_sum = 0;
  for (int h = 0; h < kNumHeadings; ++h) {
    AreaViewpoint v{{cell, h}, {}, {}};
    double sum = 0;
    for (size_t k = 0; k < visible.size(); ++k)
      if (view.in_field_of_view(v.pose, area.points[visible[k]])) {
        v.points.push_back(visible[k]);
        v.chance.push_back(chance[k]);
        sum += chance[k];
      }
    if (sum > best_sum) best_sum = sum, best = std::move(v);
  }
  if (best_sum <= 0) return std::nullopt;
  return best;
}

void add_viewpoints(const ViewGeometry& view, SearchArea& area, const DetectorRates& rates, double margin) {
  const OccupancyGrid& g = view.grid();
  const double reach = rates.range_m + margin;
  const Cell lo = g.world_to_cell(area.box.x0 - reach, area.box.z0 - reach);
  const Cell hi = g.world_to_cell(area.box.x1 + reach, area.box.z1 + reach);
  for (int row = std::max(lo.row, 0); row <= std::min(hi.row, g.height() - 1); ++row)
    for (int col = std::max(lo.col, 0); col <= std::min(hi.col, g.width() - 1); ++col)
      if (g.free({col, row}))
        if (auto v = best_heading(view, {col, row}, area, rates, reach)) area.viewpoints.push_back(std::move(*v));
}

}  // namespace

SearchMap::SearchMap(OccupancyGrid free, std::vector<KnownObject> known, const DetectorRates& target,
                     const SearchMapOptions& options, std::vector<char> extra_blocking)
    : options_(options), rates_(target), known_(std::move(known)) {
  options_.validate();
  std::vector<FloorBox> boxes;
  for (const KnownObject& k : known_) boxes.push_back(floor_box(k.position, k.box));
  std::vector<char> blocking = ViewGeometry::cells_under_tall(free, boxes, options_.camera_height_m);
  if (!extra_blocking.empty()) {
    if (extra_blocking.size() != blocking.size())
      throw Error("search map: the sight layer has " + std::to_string(extra_blocking.size()) + " cells, the map " +
                  std::to_string(blocking.size()));
    for (size_t i = 0; i < blocking.size(); ++i) blocking[i] = blocking[i] || extra_blocking[i];
  }
  std::vector<char> searchable(blocking.size(), 0);
  for (int r = 0; r < free.height(); ++r)
    for (int c = 0; c < free.width(); ++c) searchable[cell_index(free, {c, r})] = free.free({c, r});
  for (const FloorBox& b : boxes) for_cells_under(free, b, [&](Cell c) { searchable[cell_index(free, c)] = 1; });
  searchable_m2_ =
      static_cast<double>(std::count(searchable.begin(), searchable.end(), 1)) * free.resolution() * free.resolution();
  view_ = ViewGeometry(std::move(free), std::move(blocking), options_.fov_deg);
  for (const KnownObject& k : known_) areas_.push_back(area_for(k.position, k.box));
}

SearchArea SearchMap::area_for(const Eigen::Vector3f& position, const std::optional<Box3>& box) const {
  SearchArea a;
  a.box = floor_box(position, box);
  a.points = surface_points(view_.grid(), a.box, position, options_);
  add_viewpoints(view_, a, rates_, options_.view_margin_m);
  return a;
}

}  // namespace gnnav::runtime
