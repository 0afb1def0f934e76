#pragma once
// Progress for long jobs, on stderr. On a terminal it redraws one line (percentage, rate, ETA) at
// most ten times a second. When stderr is not a terminal (a log, a pipe, nohup) it prints a plain
// line every few seconds instead, and a last line with the total time, so a batch job's log
// shows it is alive. set_enabled(false) (the commands' -q) prints nothing. The unit decides how
// the rate is shown ("MB" for bytes, or e.g. "epochs").
#include <chrono>
#include <cstdint>
#include <string>

namespace gnnav {

class ProgressBar {
 public:
  enum class Unit { kBytes, kItems };
  static constexpr double kLineIntervalSeconds = 5.0;  // between plain lines when not on a terminal
  ProgressBar(std::string label, uint64_t total, Unit unit = Unit::kBytes, std::string item_name = "items");
  ~ProgressBar();
  void update(uint64_t done);  // cheap when called often: output is throttled
  void finish();               // the final state (and ends the terminal line)
  bool enabled() const { return enabled_; }
  // Forces progress on or off (the commands' -q); on, it draws or prints lines as above.
  void set_enabled(bool on) { enabled_ = on; }

 private:
  void draw(bool final_draw);
  void print_line(bool final_line);
  std::string label_, item_name_;
  uint64_t total_, done_ = 0;
  Unit unit_;
  bool enabled_ = true, terminal_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace gnnav
