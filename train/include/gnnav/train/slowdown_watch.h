#pragma once
// Notices when training slows down for a reason outside it: another process on the cores starves
// the trainer's threads (the suite once met a 9x slowdown this way, and nothing said so). Every
// epoch of a full-batch run does the same arithmetic, so its time should hold steady. Each
// epoch's seconds go in; the median of the last `window` epochs is compared with the fastest such
// median of the run. The first time it is at least `factor` times slower, add() returns the
// slowdown; after that, 0 (one warning per run). A single slow epoch (a checkpoint written, a
// page-cache miss) moves no median.
#include <cstddef>
#include <deque>
#include <limits>
#include <string>

namespace gnnav::train {

class SlowdownWatch {
 public:
  explicit SlowdownWatch(double factor = 3.0, size_t window = 9) : factor_(factor), window_(window) {}
  double add(double seconds);
  double fastest() const { return fastest_; }  // the fastest window's median, seconds
  double current() const { return current_; }  // the last window's median

 private:
  double factor_;
  size_t window_;
  std::deque<double> last_;
  double fastest_ = std::numeric_limits<double>::infinity(), current_ = 0;
  bool warned_ = false;
};

// What the machine is doing, for the warning: "load average 3.9 on 2 cores", or "" where the
// system does not say.
std::string load_description();

}  // namespace gnnav::train
