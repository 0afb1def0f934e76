#include "gnnav/runtime/search_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "png_output.h"

namespace gnnav::runtime {
namespace {

constexpr int kHeader = 28;   // title band, pixels
constexpr int kLegend = 120;  // legend band on the right, pixels

// Probability to colour (BGR): pale yellow at 0 through orange to deep red at 1.
cv::Scalar heat(double p) {
  const double t = std::clamp(p, 0.0, 1.0);
  return cv::Scalar(40.0 * (1 - t), 220.0 * (1 - t) + 20.0, 250.0);
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thickness = 1) {
  // A white halo keeps labels readable over black obstacles and the blue path.
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), thickness + 2, cv::LINE_AA);
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

}  // namespace

void write_search_png(const std::filesystem::path& path, const OccupancyGrid& grid, const SearchPicture& pic) {
  const int k = pic.pixels_per_cell;
  if (k < 4 || k > 64) throw Error(path.string() + ": pixels_per_cell must be in 4..64");
  if (grid.width() == 0 || grid.height() == 0) throw Error(path.string() + ": cannot draw an empty grid");
  // The picture covers the grid and everything drawn on it: objects stand on furniture, often
  // outside a reachable-cells grid. Cells outside the grid are light grey.
  int c0 = 0, r0 = 0, c1 = grid.width() - 1, r1 = grid.height() - 1;
  auto cover = [&](Cell c) {
    c0 = std::min(c0, c.col), c1 = std::max(c1, c.col);
    r0 = std::min(r0, c.row), r1 = std::max(r1, c.row);
  };
  for (const auto& o : pic.objects) cover(o.cell);
  for (const Cell& c : pic.targets) cover(c);
  for (const Cell& c : pic.path) cover(c);
  c0 -= 1, r0 -= 1, c1 += 1, r1 += 1;
  const int cols = c1 - c0 + 1, rows = r1 - r0 + 1;
  if (static_cast<std::int64_t>(cols) * rows * k * k > 100'000'000)
    throw Error(path.string() + ": picture would exceed 100 M pixels; lower pixels_per_cell");
  const int map_w = cols * k, map_h = rows * k;
  const int width = std::max(map_w + kLegend, 9 * static_cast<int>(pic.title.size()) + 12);
  cv::Mat img(map_h + kHeader, width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Cell centre in pixels; row 0 at the bottom (z up), below the title band.
  auto centre = [&](Cell c) { return cv::Point((c.col - c0) * k + k / 2, kHeader + (r1 - c.row) * k + k / 2); };
  for (int row = r0; row <= r1; ++row)
    for (int col = c0; col <= c1; ++col) {
      const Cell cell{col, row};
      const CellState s = grid.contains(cell) ? grid.at(cell) : CellState::kUnknown;
      const cv::Scalar colour = !grid.contains(cell)        ? cv::Scalar(225, 225, 225)
                                : s == CellState::kFree     ? cv::Scalar(255, 255, 255)
                                : s == CellState::kOccupied ? cv::Scalar(60, 60, 60)
                                                            : cv::Scalar(170, 170, 170);
      const cv::Point c = centre(cell);
      cv::rectangle(img, cv::Rect(c.x - k / 2, c.y - k / 2, k, k), colour, cv::FILLED);
    }
  cv::rectangle(img, cv::Rect(0, kHeader, map_w, map_h), cv::Scalar(0, 0, 0), 1);
  // Colours span the ranking's own range: a model's probabilities are often close together.
  double p_lo = 1, p_hi = 0;
  for (const auto& o : pic.objects)
    if (o.probability >= 0) p_lo = std::min(p_lo, o.probability), p_hi = std::max(p_hi, o.probability);
  auto shade = [&](double p) { return heat(p_hi > p_lo ? (p - p_lo) / (p_hi - p_lo) : 1.0); };

  // The path, as a polyline through cell centres, its start a blue ring.
  for (size_t i = 1; i < pic.path.size(); ++i)
    cv::line(img, centre(pic.path[i - 1]), centre(pic.path[i]), cv::Scalar(220, 120, 0), std::max(2, k / 6),
             cv::LINE_AA);
  if (!pic.path.empty()) cv::circle(img, centre(pic.path.front()), k / 2, cv::Scalar(220, 120, 0), 2, cv::LINE_AA);

  // Known objects: grey dots; candidates: discs coloured by probability, the best ranks
  // labelled; visited areas: a thick ring and their visiting order.
  std::vector<const SearchPicture::Object*> order;
  for (const auto& o : pic.objects) order.push_back(&o);
  std::sort(order.begin(), order.end(),
            [](auto* a, auto* b) { return a->probability < b->probability; });  // best on top
  const double small = 0.3 + 0.01 * k;
  for (const auto* o : order) {
    const cv::Point c = centre(o->cell);
    if (o->probability < 0) {
      cv::circle(img, c, std::max(2, k / 4), cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
      continue;
    }
    cv::circle(img, c, k / 2 + 1, shade(o->probability), cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, k / 2 + 1, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (o->visit > 0) cv::circle(img, c, k / 2 + 4, cv::Scalar(200, 0, 160), 2, cv::LINE_AA);
  }
  for (const auto* o : order) {
    if (o->probability < 0) continue;
    const cv::Point c = centre(o->cell);
    std::string label;
    if (o->visit > 0 && o->visit <= pic.labelled_visits) label = "#" + std::to_string(o->visit);
    if (o->rank > 0 && o->rank <= pic.labelled_ranks) label += (label.empty() ? "" : " ") + o->label;
    if (!label.empty()) text(img, label, {c.x + k / 2 + 3, c.y + k / 4}, small, cv::Scalar(120, 0, 100));
  }
  // The target: a green cross.
  for (const Cell& t : pic.targets) {
    const cv::Point c = centre(t);
    cv::drawMarker(img, c, cv::Scalar(0, 160, 0), cv::MARKER_TILTED_CROSS, k + 4, 3, cv::LINE_AA);
  }

  text(img, pic.title, {6, kHeader - 9}, 0.55, cv::Scalar(0, 0, 0));
  // Legend.
  const int lx = map_w + 10;
  int ly = kHeader + 16;
  auto entry = [&](auto draw, const char* what) {
    draw(cv::Point(lx + 6, ly - 4));
    text(img, what, {lx + 18, ly}, 0.4, cv::Scalar(0, 0, 0));
    ly += 20;
  };
  if (p_hi >= p_lo) {  // a ranking was drawn
    char range[64];
    std::snprintf(range, sizeof range, "P %.2f", p_hi);
    entry([&](cv::Point p) { cv::circle(img, p, 6, heat(1.0), cv::FILLED, cv::LINE_AA); }, range);
    std::snprintf(range, sizeof range, "P %.2f", p_lo);
    entry([&](cv::Point p) { cv::circle(img, p, 6, heat(0.0), cv::FILLED, cv::LINE_AA); }, range);
  }
  entry([&](cv::Point p) { cv::circle(img, p, 7, cv::Scalar(200, 0, 160), 2, cv::LINE_AA); }, "visited #n");
  entry([&](cv::Point p) { cv::circle(img, p, 3, cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA); }, "known");
  entry([&](cv::Point p) { cv::line(img, p - cv::Point(6, 0), p + cv::Point(6, 0), cv::Scalar(220, 120, 0), 3); },
        "path");
  entry([&](cv::Point p) { cv::drawMarker(img, p, cv::Scalar(0, 160, 0), cv::MARKER_TILTED_CROSS, 12, 3); }, "target");

  write_png(path, img);
}

}  // namespace gnnav::runtime
