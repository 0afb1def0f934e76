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

// Where each cell is drawn. The picture covers the grid and everything drawn on it: objects
// stand on furniture, often outside a reachable-cells grid. Cells outside the grid are light grey.
struct PictureFrame {
  int k = 0;                           // pixels per cell
  int c0 = 0, r0 = 0, c1 = 0, r1 = 0;  // the cells covered, one cell of margin around all
  int map_w = 0, map_h = 0;            // the map's pixels, below the title band
  // Cell centre in pixels; row 0 at the bottom (z up), below the title band.
  cv::Point centre(Cell c) const { return cv::Point((c.col - c0) * k + k / 2, kHeader + (r1 - c.row) * k + k / 2); }
};

PictureFrame picture_frame(const std::filesystem::path& path, const OccupancyGrid& grid, const SearchPicture& pic) {
  PictureFrame f;
  f.k = pic.pixels_per_cell;
  if (f.k < 4 || f.k > 64) throw Error(path.string() + ": pixels_per_cell must be in 4..64");
  if (grid.width() == 0 || grid.height() == 0) throw Error(path.string() + ": cannot draw an empty grid");
  f.c1 = grid.width() - 1, f.r1 = grid.height() - 1;
  auto cover = [&](Cell c) {
    f.c0 = std::min(f.c0, c.col), f.c1 = std::max(f.c1, c.col);
    f.r0 = std::min(f.r0, c.row), f.r1 = std::max(f.r1, c.row);
  };
  for (const auto& o : pic.objects) cover(o.cell);
  for (const Cell& c : pic.targets) cover(c);
  for (const Cell& c : pic.path) cover(c);
  f.c0 -= 1, f.r0 -= 1, f.c1 += 1, f.r1 += 1;
  const int cols = f.c1 - f.c0 + 1, rows = f.r1 - f.r0 + 1;
  if (static_cast<std::int64_t>(cols) * rows * f.k * f.k > 100'000'000)
    throw Error(path.string() + ": picture would exceed 100 M pixels; lower pixels_per_cell");
  f.map_w = cols * f.k, f.map_h = rows * f.k;
  return f;
}

void draw_cells(cv::Mat& img, const OccupancyGrid& grid, const PictureFrame& f) {
  const int k = f.k;
  for (int row = f.r0; row <= f.r1; ++row)
    for (int col = f.c0; col <= f.c1; ++col) {
      const Cell cell{col, row};
      const CellState s = grid.contains(cell) ? grid.at(cell) : CellState::kUnknown;
      const cv::Scalar colour = !grid.contains(cell)        ? cv::Scalar(225, 225, 225)
                                : s == CellState::kFree     ? cv::Scalar(255, 255, 255)
                                : s == CellState::kOccupied ? cv::Scalar(60, 60, 60)
                                                            : cv::Scalar(170, 170, 170);
      const cv::Point c = f.centre(cell);
      cv::rectangle(img, cv::Rect(c.x - k / 2, c.y - k / 2, k, k), colour, cv::FILLED);
    }
  cv::rectangle(img, cv::Rect(0, kHeader, f.map_w, f.map_h), cv::Scalar(0, 0, 0), 1);
}

void draw_regions(cv::Mat& img, const OccupancyGrid& grid, const PictureFrame& f,
                  const std::vector<SearchPicture::Region>& regions) {
  const int k = f.k;
  const cv::Scalar outline(170, 110, 20);
  for (const auto& r : regions) {
    for (int row = std::max(r.first.row, f.r0); row <= std::min(r.last.row, f.r1); ++row)
      for (int col = std::max(r.first.col, f.c0); col <= std::min(r.last.col, f.c1); ++col)
        if (grid.contains({col, row}) && grid.at({col, row}) == CellState::kOccupied) {
          const cv::Point c = f.centre({col, row});
          cv::rectangle(img, cv::Rect(c.x - k / 2, c.y - k / 2, k, k), cv::Scalar(120, 120, 120), cv::FILLED);
        }
    const cv::Point top_left = f.centre({r.first.col, r.last.row}) - cv::Point(k / 2, k / 2);
    const cv::Point bottom_right = f.centre({r.last.col, r.first.row}) + cv::Point(k / 2, k / 2);
    cv::rectangle(img, top_left, bottom_right, outline, 2);
    text(img, r.label, top_left + cv::Point(4, 16), 0.5, outline, 1);
  }
}

// Colours span the ranking's own range: a model's probabilities are often close together.
struct ProbabilityRange {
  double lo = 1, hi = 0;  // hi < lo: no candidate was drawn
  explicit ProbabilityRange(const std::vector<SearchPicture::Object>& objects) {
    for (const auto& o : objects)
      if (o.probability >= 0) lo = std::min(lo, o.probability), hi = std::max(hi, o.probability);
  }
  cv::Scalar shade(double p) const { return heat(hi > lo ? (p - lo) / (hi - lo) : 1.0); }
};

// The path, as a polyline through cell centres, its start a blue ring.
void draw_path(cv::Mat& img, const PictureFrame& f, const std::vector<Cell>& path) {
  const int k = f.k;
  for (size_t i = 1; i < path.size(); ++i)
    cv::line(img, f.centre(path[i - 1]), f.centre(path[i]), cv::Scalar(220, 120, 0), std::max(2, k / 6), cv::LINE_AA);
  if (!path.empty()) cv::circle(img, f.centre(path.front()), k / 2, cv::Scalar(220, 120, 0), 2, cv::LINE_AA);
}

// Known objects: grey dots; candidates: discs coloured by probability, the best ranks
// labelled; visited areas: a thick ring and their visiting order.
void draw_objects(cv::Mat& img, const PictureFrame& f, const SearchPicture& pic, const ProbabilityRange& range) {
  const int k = f.k;
  std::vector<const SearchPicture::Object*> order;
  for (const auto& o : pic.objects) order.push_back(&o);
  std::sort(order.begin(), order.end(),
            [](auto* a, auto* b) { return a->probability < b->probability; });  // best on top
  for (const auto* o : order) {
    const cv::Point c = f.centre(o->cell);
    if (o->probability < 0) {
      cv::circle(img, c, std::max(2, k / 4), cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
      continue;
    }
    cv::circle(img, c, k / 2 + 1, range.shade(o->probability), cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, k / 2 + 1, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    if (o->visit > 0) cv::circle(img, c, k / 2 + 4, cv::Scalar(200, 0, 160), 2, cv::LINE_AA);
  }
  // Labels after every disc, so no disc covers one.
  const double small = 0.3 + 0.01 * k;
  for (const auto* o : order) {
    if (o->probability < 0) continue;
    const cv::Point c = f.centre(o->cell);
    std::string label;
    if (o->visit > 0 && o->visit <= pic.labelled_visits) label = "#" + std::to_string(o->visit);
    if (o->rank > 0 && o->rank <= pic.labelled_ranks) label += (label.empty() ? "" : " ") + o->label;
    if (!label.empty()) text(img, label, {c.x + k / 2 + 3, c.y + k / 4}, small, cv::Scalar(120, 0, 100));
  }
}

// The targets: green crosses.
void draw_targets(cv::Mat& img, const PictureFrame& f, const std::vector<Cell>& targets) {
  for (const Cell& t : targets)
    cv::drawMarker(img, f.centre(t), cv::Scalar(0, 160, 0), cv::MARKER_TILTED_CROSS, f.k + 4, 3, cv::LINE_AA);
}

// The legend, in the band right of the map.
void draw_legend(cv::Mat& img, const PictureFrame& f, const ProbabilityRange& range) {
  const int lx = f.map_w + 10;
  int ly = kHeader + 16;
  auto entry = [&](auto draw, const char* what) {
    draw(cv::Point(lx + 6, ly - 4));
    text(img, what, {lx + 18, ly}, 0.4, cv::Scalar(0, 0, 0));
    ly += 20;
  };
  if (range.hi >= range.lo) {  // a ranking was drawn
    char label[64];
    std::snprintf(label, sizeof label, "P %.2f", range.hi);
    entry([&](cv::Point p) { cv::circle(img, p, 6, heat(1.0), cv::FILLED, cv::LINE_AA); }, label);
    std::snprintf(label, sizeof label, "P %.2f", range.lo);
    entry([&](cv::Point p) { cv::circle(img, p, 6, heat(0.0), cv::FILLED, cv::LINE_AA); }, label);
  }
  entry([&](cv::Point p) { cv::circle(img, p, 7, cv::Scalar(200, 0, 160), 2, cv::LINE_AA); }, "visited #n");
  entry([&](cv::Point p) { cv::circle(img, p, 3, cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA); }, "known");
  entry([&](cv::Point p) { cv::line(img, p - cv::Point(6, 0), p + cv::Point(6, 0), cv::Scalar(220, 120, 0), 3); },
        "path");
  entry([&](cv::Point p) { cv::drawMarker(img, p, cv::Scalar(0, 160, 0), cv::MARKER_TILTED_CROSS, 12, 3); }, "target");
}

}  // namespace

void write_search_png(const std::filesystem::path& path, const OccupancyGrid& grid, const SearchPicture& pic) {
  const PictureFrame frame = picture_frame(path, grid, pic);
  const int width = std::max(frame.map_w + kLegend, 9 * static_cast<int>(pic.title.size()) + 12);
  cv::Mat img(frame.map_h + kHeader, width, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_cells(img, grid, frame);
  draw_regions(img, grid, frame, pic.regions);
  const ProbabilityRange range(pic.objects);
  draw_path(img, frame, pic.path);
  draw_objects(img, frame, pic, range);
  draw_targets(img, frame, pic.targets);
  text(img, pic.title, {6, kHeader - 9}, 0.55, cv::Scalar(0, 0, 0));
  draw_legend(img, frame, range);
  write_png(path, img);
}

}  // namespace gnnav::runtime
