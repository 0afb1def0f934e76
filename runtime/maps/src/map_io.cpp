#include "gnnav/runtime/map_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "png_output.h"

namespace gnnav::runtime {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

struct YamlEntry {
  std::string value;
  int line;
};

class MapYaml {
 public:
  MapYaml(std::string name, std::map<std::string, YamlEntry> entries, int lines)
      : name_(std::move(name)), entries_(std::move(entries)), lines_(lines) {}

  Error error(int line, const std::string& what) const {
    return Error(name_ + ": line " + std::to_string(line) + ": " + what);
  }
  const YamlEntry& required(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) {
      throw error(lines_, "end of file reached without the required key '" + key + "'");
    }
    return it->second;
  }
  const YamlEntry* optional(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }
  double number(const std::string& key, std::string_view text, int line) const {
    text = trim(text);
    double v = 0;
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
      throw error(line, key + ": expected a number, got '" + std::string(text) + "'");
    }
    return v;
  }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const YamlEntry* e = fallback ? optional(key) : &required(key);
    if (e == nullptr) return *fallback;
    return number(key, e->value, e->line);
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::map<std::string, YamlEntry> entries_;
  int lines_;
};

// A value as the key's checks read it: a scalar as it is, a flat list as "[a, b, c]".
std::string entry_text(const YAML::Node& v, const std::string& name, const std::string& key, int line) {
  if (v.IsScalar()) return v.Scalar();
  if (v.IsNull()) return "";
  if (v.IsSequence()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) break;
      out += (i ? ", " : "") + v[i].Scalar();
    }
    if (out.size() > 1 || v.size() == 0) return out + "]";
  }
  throw Error(name + ": line " + std::to_string(line) + ": " + key + ": expected a value or a list of numbers");
}

// The map's YAML through yaml-cpp, the parser map_server uses: any YAML layout it accepts
// (indentation, flow style, quotes, comments), one top-level map of keys.
MapYaml read_map_yaml(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string text = read_whole_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name + ": line " + std::to_string(e.mark.line + 1) + ": not YAML (" + e.msg +
                "); expected 'key: value' lines as map_server reads them");
  }
  if (!root.IsMap()) throw Error(name + ": line 1: expected 'key: value' lines (image, resolution, origin, ...)");
  std::map<std::string, YamlEntry> entries;
  for (const auto& kv : root) {
    const int line = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar())
      throw Error(name + ": line " + std::to_string(line) + ": expected a plain key ('key: value')");
    const std::string key = kv.first.Scalar();
    if (auto it = entries.find(key); it != entries.end()) {
      throw Error(name + ": line " + std::to_string(line) + ": duplicate key '" + key + "' (first on line " +
                  std::to_string(it->second.line) + ")");
    }
    entries.emplace(key, YamlEntry{entry_text(kv.second, name, key, line), line});
  }
  const int lines =
      static_cast<int>(std::count(text.begin(), text.end(), '\n')) + (text.empty() || text.back() == '\n' ? 0 : 1);
  return MapYaml(name, std::move(entries), std::max(lines, 1));
}

}  // namespace

OccupancyGrid load_ros_map(const std::filesystem::path& yaml_path) {
  const MapYaml yaml = read_map_yaml(yaml_path);

  const YamlEntry& image = yaml.required("image");
  if (image.value.empty()) throw yaml.error(image.line, "image: empty path");
  const double resolution = yaml.number("resolution");
  if (!(resolution > 0)) throw yaml.error(yaml.required("resolution").line, "resolution must be positive");

  const YamlEntry& origin = yaml.required("origin");
  std::string_view o = origin.value;
  if (o.size() < 2 || o.front() != '[' || o.back() != ']') {
    throw yaml.error(origin.line, "origin: expected [x, y, yaw], got '" + origin.value + "'");
  }
  o = o.substr(1, o.size() - 2);
  std::vector<double> pose;
  while (true) {
    const auto comma = o.find(',');
    pose.push_back(yaml.number("origin", o.substr(0, comma), origin.line));
    if (comma == std::string_view::npos) break;
    o.remove_prefix(comma + 1);
  }
  if (pose.size() != 3)
    throw yaml.error(origin.line, "origin: expected 3 numbers [x, y, yaw], got " + std::to_string(pose.size()));
  if (std::abs(pose[2]) > 1e-9) throw yaml.error(origin.line, "origin: a rotated map (yaw != 0) is not supported");

  bool negate = false;
  if (const YamlEntry* n = yaml.optional("negate")) {
    if (n->value == "0" || n->value == "false") {
      negate = false;
    } else if (n->value == "1" || n->value == "true") {
      negate = true;
    } else {
      throw yaml.error(n->line, "negate: expected 0, 1, true or false, got '" + n->value + "'");
    }
  }
  // map_server's documented defaults.
  const double occupied_thresh = yaml.number("occupied_thresh", 0.65);
  const double free_thresh = yaml.number("free_thresh", 0.196);
  if (!(free_thresh >= 0 && free_thresh <= occupied_thresh && occupied_thresh <= 1)) {
    const YamlEntry* e = yaml.optional("free_thresh") ? yaml.optional("free_thresh") : yaml.optional("occupied_thresh");
    throw yaml.error(e != nullptr ? e->line : 1, "need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  if (const YamlEntry* m = yaml.optional("mode"); m != nullptr && m->value != "trinary" && m->value != "scale") {
    throw yaml.error(m->line, "mode: only trinary and scale are supported, got '" + m->value + "'");
  }

  std::filesystem::path image_path = image.value;
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  if (!std::filesystem::is_regular_file(image_path)) {
    throw yaml.error(image.line, "image file " + image_path.string() + " does not exist");
  }
  const cv::Mat img = cv::imread(image_path.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty() || img.type() != CV_8UC1) {
    throw yaml.error(image.line, "cannot decode image " + image_path.string());
  }
  OccupancyGrid grid(pose[0], pose[1], resolution, img.cols, img.rows, CellState::kUnknown);
  for (int y = 0; y < img.rows; ++y) {
    const unsigned char* px = img.ptr<unsigned char>(y);
    const int row = img.rows - 1 - y;  // the image's top row is the map's far (+y) edge
    for (int x = 0; x < img.cols; ++x) {
      const double p = negate ? px[x] / 255.0 : (255.0 - px[x]) / 255.0;
      if (p > occupied_thresh) {
        grid.set({x, row}, CellState::kOccupied);
      } else if (p < free_thresh) {
        grid.set({x, row}, CellState::kFree);
      }
    }
  }
  return grid;
}

void write_grid_png(const std::filesystem::path& path, const OccupancyGrid& grid, const std::vector<Cell>& path_cells,
                    const std::vector<Cell>& marked, const GridPictureOptions& options) {
  const int k = options.pixels_per_cell;
  if (k < 1 || k > 64) throw Error(path.string() + ": pixels_per_cell must be in 1..64");
  if (grid.width() == 0 || grid.height() == 0) throw Error(path.string() + ": cannot draw an empty grid");
  if (static_cast<std::int64_t>(grid.width()) * grid.height() * k * k > 400'000'000) {
    throw Error(path.string() + ": picture would exceed 400 M pixels; lower pixels_per_cell");
  }
  cv::Mat img(grid.height() * k, grid.width() * k, CV_8UC3);
  auto paint = [&](Cell c, const cv::Vec3b& bgr) {
    if (!grid.contains(c)) return;
    const int top = (grid.height() - 1 - c.row) * k;  // row 0 at the bottom: z up
    img(cv::Rect(c.col * k, top, k, k)).setTo(cv::Scalar(bgr[0], bgr[1], bgr[2]));
  };
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      const CellState s = grid.at({col, row});
      paint({col, row}, s == CellState::kFree       ? cv::Vec3b(255, 255, 255)
                        : s == CellState::kOccupied ? cv::Vec3b(0, 0, 0)
                                                    : cv::Vec3b(128, 128, 128));
    }
  }
  for (const Cell& c : path_cells) paint(c, cv::Vec3b(255, 80, 0));
  for (const Cell& c : marked) paint(c, cv::Vec3b(0, 0, 255));
  write_png(path, img);
}

}  // namespace gnnav::runtime
