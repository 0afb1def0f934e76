#include "gnnav/eval/detector_params.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::eval {

DetectorParams DetectorParams::load(const std::filesystem::path& csv) {
  return parse(read_whole_file(csv), csv.string());
}

DetectorParams DetectorParams::parse(std::string_view text, const std::string& name) {
  DetectorParams p;
  std::vector<std::string_view> header;
  int col_scene = -1, col_class = -1, col_tp = -1, col_fp = -1, col_dist = -1;
  for_each_line(text, [&](std::string_view line, size_t line_no) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) return;
    const auto cells = split(line, ',');
    if (header.empty()) {
      header = cells;
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "scene_type") col_scene = static_cast<int>(i);
        if (cells[i] == "class") col_class = static_cast<int>(i);
        if (cells[i] == "TP_rate") col_tp = static_cast<int>(i);
        if (cells[i] == "FP_rate") col_fp = static_cast<int>(i);
        if (cells[i] == "dist") col_dist = static_cast<int>(i);
      }
      if (col_scene < 0 || col_class < 0 || col_tp < 0 || col_fp < 0 || col_dist < 0)
        throw Error(name + ": line 1: expected a header with scene_type, class, TP_rate, FP_rate and dist");
      return;
    }
    if (cells.size() != header.size())
      throw Error(name + ": line " + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
                  " comma-separated fields, found " + std::to_string(cells.size()));
    auto number = [&](int col, const char* what, double lo, double hi) {
      const std::string_view s = cells[static_cast<size_t>(col)];
      double v = 0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || v < lo || v > hi)
        throw Error(name + ": line " + std::to_string(line_no) + ", column " + std::to_string(col + 1) + ": expected " +
                    what);
      return v;
    };
    ClassDetection d;
    d.true_positive = number(col_tp, "a rate in [0, 1] (TP_rate)", 0, 1);
    d.false_positive = number(col_fp, "a rate in [0, 1] (FP_rate)", 0, 1);
    d.range_m = number(col_dist, "a distance in metres in (0, 100] (dist)", 1e-6, 100);
    p.table_[{std::string(cells[static_cast<size_t>(col_scene)]), std::string(cells[static_cast<size_t>(col_class)])}] =
        d;
  });
  if (header.empty()) throw Error(name + ": empty file (expected a CSV header)");
  return p;
}

ClassDetection DetectorParams::get(const std::string& room_type, const std::string& cls) const {
  const auto it = table_.find({room_type, cls});
  return it == table_.end() ? kDefault : it->second;
}

}  // namespace gnnav::eval
