#include "gnnav/runtime/detector_profile.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <vector>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::runtime {

double DetectorRates::detection_probability(double d) const {
  if (d <= range_m) return true_positive;
  if (hard_range || d > reach_m()) return 0.0;
  return true_positive * std::exp(-(d - range_m) * (d - range_m));
}

namespace {

struct ProfileColumns {
  int scene = -1, cls = -1, tp = -1, fp = -1, dist = -1;
  size_t count = 0;
};

ProfileColumns profile_columns(const std::vector<std::string_view>& cells, const std::string& name) {
  ProfileColumns c;
  c.count = cells.size();
  for (size_t i = 0; i < cells.size(); ++i) {
    const int col = static_cast<int>(i);
    if (cells[i] == "scene_type") c.scene = col;
    if (cells[i] == "class") c.cls = col;
    if (cells[i] == "TP_rate") c.tp = col;
    if (cells[i] == "FP_rate") c.fp = col;
    if (cells[i] == "dist") c.dist = col;
  }
  if (c.cls < 0 || c.tp < 0 || c.fp < 0 || c.dist < 0)
    throw Error(name + ": line 1: expected a header with class, TP_rate, FP_rate and dist (and optionally scene_type)");
  return c;
}

double profile_number(const std::vector<std::string_view>& cells, int col, const char* what, double lo, double hi,
                      const std::string& where) {
  const std::string_view s = cells[static_cast<size_t>(col)];
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || v < lo || v > hi)
    throw Error(where + ", column " + std::to_string(col + 1) + ": expected " + what + ", found \"" + std::string(s) +
                "\"");
  return v;
}

}  // namespace

DetectorProfile DetectorProfile::load(const std::filesystem::path& csv) {
  return parse(read_whole_file(csv), csv.string());
}

DetectorProfile DetectorProfile::parse(std::string_view text, const std::string& name) {
  DetectorProfile p;
  std::optional<ProfileColumns> cols;
  for_each_line(text, [&](std::string_view line, size_t line_no) {
    if (line.empty()) return;
    const auto cells = split(line, ',');
    if (!cols) {
      cols = profile_columns(cells, name);
      return;
    }
    const std::string where = name + ": line " + std::to_string(line_no);
    if (cells.size() != cols->count)
      throw Error(where + ": expected " + std::to_string(cols->count) + " comma-separated fields, found " +
                  std::to_string(cells.size()));
    DetectorRates d;
    d.true_positive = profile_number(cells, cols->tp, "a rate in [0, 1] (TP_rate)", 0, 1, where);
    d.false_positive = profile_number(cells, cols->fp, "a rate in [0, 1] (FP_rate)", 0, 1, where);
    d.range_m = profile_number(cells, cols->dist, "a distance in metres in (0, 100] (dist)", 1e-6, 100, where);
    const std::string cls(cells[static_cast<size_t>(cols->cls)]);
    if (cls.empty()) throw Error(where + ", column " + std::to_string(cols->cls + 1) + ": expected a class name");
    p.set(cols->scene < 0 ? "" : std::string(cells[static_cast<size_t>(cols->scene)]), cls, d);
  });
  if (!cols) throw Error(name + ": empty file (expected a CSV header)");
  return p;
}

DetectorRates DetectorProfile::get(const std::string& room_type, const std::string& cls) const {
  if (const auto it = table_.find({room_type, cls}); it != table_.end()) return it->second;
  if (const auto it = table_.find({"", cls}); it != table_.end()) return it->second;
  return kDefault;
}

bool DetectorProfile::has(const std::string& room_type, const std::string& cls) const {
  return table_.count({room_type, cls}) > 0 || table_.count({"", cls}) > 0;
}

void DetectorProfile::set(const std::string& room_type, const std::string& cls, const DetectorRates& rates) {
  table_[{room_type, cls}] = rates;
}

}  // namespace gnnav::runtime
