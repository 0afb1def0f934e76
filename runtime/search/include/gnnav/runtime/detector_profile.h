#pragma once
// How well the robot's detector sees each object class: the numbers the searcher sizes its
// looks and its verification to, and the simulator draws detections from.
//   true_positive   P(detected | in the field of view, within range, in line of sight)
//   false_positive  P(a false detection of the class somewhere in the field of view), per frame
//   range_m         the mean distance of its detections; beyond it the chance of a detection
//                   falls as exp(-(d - range)^2) (COS-POMDP's "fan-far" model)
//
// The file is a CSV with a header naming at least `class`, `TP_rate`, `FP_rate` and `dist`,
// and optionally `scene_type` (the room type a row applies to; without it, every room type):
// COS-POMDP's measurements of a YOLOv5 detector in AI2-THOR
// (../shared/data/thor/cos_pomdp/detector_params.csv) are such a file, and the default of the
// evaluation. Other columns are ignored.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace gnnav::runtime {

struct DetectorRates {
  double true_positive = 0.7, false_positive = 0.05, range_m = 1.8;
  bool hard_range = false;  // nothing is seen beyond range_m (an ideal detector), no fan-far tail
  // P(a detection | the object in view at distance d): the fan-far model above.
  double detection_probability(double distance_m) const;
  // How far a detection can reach at all: beyond range + 3 m the fan-far chance is below 1e-4.
  double reach_m() const { return hard_range ? range_m : range_m + 3.0; }
};

class DetectorProfile {
 public:
  // Rates for classes the profile lacks: roughly the COS-POMDP table's medians (TP 0.76, FP 0.05,
  // 1.9 m), rounded down to be conservative. The library's default profile is empty: every class
  // has these.
  static constexpr DetectorRates kDefault{0.7, 0.05, 1.8, false};

  // Throws gnnav::Error naming the file, the line and (for a bad number) the column.
  static DetectorProfile load(const std::filesystem::path& csv);
  static DetectorProfile parse(std::string_view text, const std::string& name);

  // The class's rates in a room type ("kitchen", ...): its row for the room type, else its row
  // for every room type, else kDefault.
  DetectorRates get(const std::string& room_type, const std::string& cls) const;
  bool has(const std::string& room_type, const std::string& cls) const;
  void set(const std::string& room_type, const std::string& cls, const DetectorRates& rates);
  size_t size() const { return table_.size(); }

 private:
  std::map<std::pair<std::string, std::string>, DetectorRates> table_;  // ("" = every room type, class)
};

}  // namespace gnnav::runtime
