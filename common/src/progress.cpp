#include "gnnav/common/progress.h"

#include <unistd.h>

#include <cstdio>

namespace gnnav {

ProgressBar::ProgressBar(std::string label, uint64_t total, Unit unit, std::string item_name)
    : label_(std::move(label)), item_name_(std::move(item_name)), total_(total), unit_(unit),
      enabled_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && !finished_ && done_ > 0) std::fputc('\n', stderr);
}

void ProgressBar::update(uint64_t done) {
  done_ = done;
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (total_ > 0) done_ = total_;
  draw(true);
  std::fputc('\n', stderr);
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
    std::fprintf(stderr, "\r%s [%s] %5.1f%% %8.1f MB/s  %s %5.1fs ", label_.c_str(), bar, frac * 100.0,
                 rate / 1e6, final_draw ? "took" : "ETA", final_draw ? secs : eta);
  } else {
    std::fprintf(stderr, "\r%s [%s] %llu/%llu %s  %.2f %s/s  %s %5.1fs ", label_.c_str(), bar,
                 static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
                 item_name_.c_str(), rate, item_name_.c_str(), final_draw ? "took" : "ETA",
                 final_draw ? secs : eta);
  }
  std::fflush(stderr);
}

}  // namespace gnnav
