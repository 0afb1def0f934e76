#include "gnnav/train/slowdown_watch.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace gnnav::train {

double SlowdownWatch::add(double seconds) {
  last_.push_back(seconds);
  if (last_.size() > window_) last_.pop_front();
  if (last_.size() < window_) return 0;
  std::vector<double> sorted(last_.begin(), last_.end());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(window_ / 2), sorted.end());
  current_ = sorted[window_ / 2];
  fastest_ = std::min(fastest_, current_);
  if (warned_ || current_ < factor_ * fastest_) return 0;
  warned_ = true;
  return current_ / fastest_;
}

std::string load_description() {
  double load[1];
  if (getloadavg(load, 1) != 1) return "";
  char out[64];
  std::snprintf(out, sizeof out, "load average %.1f on %u cores", load[0], std::thread::hardware_concurrency());
  return out;
}

}  // namespace gnnav::train
