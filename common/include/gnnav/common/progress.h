#pragma once
// A progress bar for long jobs: on a terminal it redraws one line on stderr (percentage, rate,
// ETA) at most ten times a second; when stderr is not a terminal it prints nothing, so logs and
// pipes stay clean. The unit decides how the rate is shown ("MB" for bytes, or e.g. "epochs").
#include <chrono>
#include <cstdint>
#include <string>

namespace gnnav {

class ProgressBar {
 public:
  enum class Unit { kBytes, kItems };
  ProgressBar(std::string label, uint64_t total, Unit unit = Unit::kBytes, std::string item_name = "items");
  ~ProgressBar();
  void update(uint64_t done);  // cheap when called often: redraws are throttled
  void finish();               // draws the final state and ends the line
  bool enabled() const { return enabled_; }
  // Forces the bar on or off regardless of the terminal (tests, --progress/--quiet flags).
  void set_enabled(bool on) { enabled_ = on; }

 private:
  void draw(bool final_draw);
  std::string label_, item_name_;
  uint64_t total_, done_ = 0;
  Unit unit_;
  bool enabled_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace gnnav
