#pragma once
// How well a detector sees each object class, per room type: COS-POMDP's measurements of a
// YOLOv5 detector in AI2-THOR (../shared/data/thor/cos_pomdp/detector_params.csv, columns
// scene_type, class, TP, FN, TP_rate, FP, FP_off, TN, FP_rate, dist).
//   true_positive   P(detected | in the field of view, within range, in line of sight)
//   false_positive  P(a false detection of the class somewhere in the field of view) per step
//   range_m         the mean distance of its detections; beyond it the chance of a detection
//                   falls as exp(-(d - range)^2) (COS-POMDP's "fan-far" model)
#include <filesystem>
#include <map>
#include <string>
#include <utility>

namespace gnnav::eval {

struct ClassDetection {
  double true_positive = 0.7, false_positive = 0.05, range_m = 1.8;
};

class DetectorParams {
 public:
  // Defaults for classes the table lacks: roughly the table's medians (TP 0.76, FP 0.05,
  // 1.9 m), rounded down to be conservative.
  static constexpr ClassDetection kDefault{0.7, 0.05, 1.8};

  // Throws gnnav::Error naming the file and line for a malformed row.
  static DetectorParams load(const std::filesystem::path& csv);
  static DetectorParams parse(std::string_view text, const std::string& name);

  // The class's parameters in a room type ("kitchen", ...), kDefault if the table lacks it.
  ClassDetection get(const std::string& room_type, const std::string& cls) const;
  bool has(const std::string& room_type, const std::string& cls) const { return table_.count({room_type, cls}) > 0; }
  size_t size() const { return table_.size(); }

 private:
  std::map<std::pair<std::string, std::string>, ClassDetection> table_;
};

}  // namespace gnnav::eval
