#include "image_queue.h"

#include <utility>

namespace gnnav::dataset {

ImageQueue::ImageQueue(unsigned threads, ParseFn parse) : parse_(std::move(parse)) {
  for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ImageQueue::~ImageQueue() {
  {
    // Reached without drain() only when the reader failed: the images still waiting are dropped,
    // so the workers stop after the ones they hold.
    std::lock_guard<std::mutex> lock(mutex_);
    next_ = images_.size();
    waiting_bytes_ = 0;
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& w : workers_) w.join();
}

void ImageQueue::add(const std::vector<Image>& images) {
  if (images.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Image& i : images) waiting_bytes_ += i.end - i.begin;
    images_.insert(images_.end(), images.begin(), images.end());
  }
  work_ready_.notify_all();
}

bool ImageQueue::take(std::vector<Image>& out) {
  out.clear();
  while (next_ < images_.size() && out.size() < kTake) {
    const Image& i = images_[next_++];
    waiting_bytes_ -= i.end - i.begin;
    out.push_back(i);
  }
  return !out.empty();
}

// Parses the images unless one earlier in the file failed; records a failure if it is the
// earliest so far. error_index_ is read without the lock only to skip work: a stale value
// merely parses an image whose result is then dropped.
void ImageQueue::parse_taken(unsigned thread, const std::vector<Image>& images) {
  for (const Image& i : images) {
    if (i.index > error_index_.load(std::memory_order_relaxed)) return;
    try {
      parse_(thread, i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (i.index < error_index_.load(std::memory_order_relaxed)) {
        error_index_.store(i.index, std::memory_order_relaxed);
        error_ = std::current_exception();
      }
      return;
    }
  }
}

void ImageQueue::work(unsigned thread) {
  std::vector<Image> mine;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    work_ready_.wait(lock, [&] { return stopping_ || next_ < images_.size(); });
    if (!take(mine)) return;  // stopping, and nothing waits
    ++busy_;
    lock.unlock();
    parse_taken(thread, mine);
    lock.lock();
    if (--busy_ == 0) all_idle_.notify_all();
  }
}

void ImageQueue::help(size_t keep_bytes) {
  std::vector<Image> mine;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (waiting_bytes_ <= keep_bytes || !take(mine)) return;
    }
    parse_taken(0, mine);
  }
}

void ImageQueue::drain() {
  help(0);
  std::unique_lock<std::mutex> lock(mutex_);
  all_idle_.wait(lock, [&] { return busy_ == 0; });
  images_.clear();
  next_ = 0;
  waiting_bytes_ = 0;
  if (error_) std::rethrow_exception(error_);
}

bool ImageQueue::failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_ != nullptr;
}

}  // namespace gnnav::dataset
