#pragma once
// Is a share the chance it claims? A reliability diagram of (share, outcome) pairs: the pairs
// fall into `bins` equal-width bins of the share; in each, the mean share (confidence) beside
// the fraction of outcomes that came true (frequency). The expected calibration error weighs
// each bin's gap by its count:
//     ECE = sum_b (n_b / N) * |frequency_b - confidence_b|
// (Guo et al. 2017, "On Calibration of Modern Neural Networks"). `gnnav eval prior` adds one pair
// per known furniture type of each case: the type's share of where the target is, and whether
// the type holds an instance of it.
#include <string>
#include <vector>

#include "gnnav/common/json_writer.h"

namespace gnnav::eval {

class Reliability {
 public:
  explicit Reliability(int bins = 10)
      : count_(static_cast<size_t>(bins), 0), share_(count_.size(), 0.0), hits_(count_.size(), 0.0) {}
  void add(double share, bool came_true);
  double ece() const;
  size_t pairs() const;
  int bins() const { return static_cast<int>(count_.size()); }
  // {"ece", "pairs", "bins": [{"lo", "hi", "count", "confidence", "frequency"}]}: the report's
  // calibration.ORDERING object.
  void to_json(JsonWriter& j) const;
  double confidence(int b) const { return count_[b] ? share_[b] / count_[b] : 0.0; }
  double frequency(int b) const { return count_[b] ? hits_[b] / count_[b] : 0.0; }
  size_t count(int b) const { return count_[b]; }

 private:
  std::vector<size_t> count_;
  std::vector<double> share_, hits_;
};

// The diagram as a PNG: frequency against confidence per bin, one colour per named curve, the
// diagonal for reference. Written atomically; throws gnnav::Error when it cannot be.
void write_reliability_chart(const std::string& png, const std::vector<std::pair<std::string, Reliability>>& curves);

}  // namespace gnnav::eval
