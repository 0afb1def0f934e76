#include "gnnav/common/progress.h"

#include <unistd.h>

#include <cstdio>

namespace gnnav {

ProgressBar::ProgressBar(std::string label, uint64_t total, Unit unit, std::string item_name)
    : label_(std::move(label)),
      item_name_(std::move(item_name)),
      total_(total),
      unit_(unit),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && terminal_ && !finished_ && done_ > 0) std::fputc('\n', stderr);
}

void ProgressBar::update(uint64_t done) {
  done_ = done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw(false);
  } else if (std::chrono::duration<double>(now - last_draw_).count() >= kLineIntervalSeconds) {
    last_draw_ = now;
    print_line(false);
  }
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (total_ > 0) done_ = total_;
  if (!terminal_) {
    // A job that never printed a line (under one interval) stays silent in a log.
    if (last_draw_ != start_) print_line(true);
    return;
  }
  draw(true);
  std::fputc('\n', stderr);
}

void ProgressBar::print_line(bool final_line) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = secs > 0 ? static_cast<double>(done_) / secs : 0.0;
  const double eta = rate > 0 && total_ > done_ ? static_cast<double>(total_ - done_) / rate : 0.0;
  const double pct = total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 0.0;
  if (unit_ == Unit::kBytes)
    std::fprintf(stderr, "%s: %.1f of %.1f MB (%.0f%%), %.1f MB/s, %s %.0f s\n", label_.c_str(),
                 static_cast<double>(done_) / 1e6, static_cast<double>(total_) / 1e6, pct, rate / 1e6,
                 final_line ? "took" : "ETA", final_line ? secs : eta);
  else
    std::fprintf(stderr, "%s: %llu of %llu %s (%.0f%%), %.2f %s/s, %s %.0f s\n", label_.c_str(),
                 static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_), item_name_.c_str(),
                 pct, rate, item_name_.c_str(), final_line ? "took" : "ETA", final_line ? secs : eta);
  std::fflush(stderr);
}

void ProgressBar::draw(bool final_draw) {
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double frac = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 0.0;
  if (frac > 1.0) frac = 1.0;
  const int width = 30;
  int filled = static_cast<int>(frac * width);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '-';
  bar[width] = '\0';
  double rate = secs > 0 ? static_cast<double>(done_) / secs : 0.0;
  double eta = rate > 0 && total_ > done_ ? static_cast<double>(total_ - done_) / rate : 0.0;
  if (unit_ == Unit::kBytes) {
    std::fprintf(stderr, "\r%s [%s] %5.1f%% %8.1f MB/s  %s %5.1fs ", label_.c_str(), bar, frac * 100.0, rate / 1e6,
                 final_draw ? "took" : "ETA", final_draw ? secs : eta);
  } else {
    std::fprintf(stderr, "\r%s [%s] %llu/%llu %s  %.2f %s/s  %s %5.1fs ", label_.c_str(), bar,
                 static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_), item_name_.c_str(),
                 rate, item_name_.c_str(), final_draw ? "took" : "ETA", final_draw ? secs : eta);
  }
  std::fflush(stderr);
}

}  // namespace gnnav
