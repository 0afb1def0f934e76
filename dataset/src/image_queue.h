#pragma once
// The images the splitter has found, waiting to be parsed, shared by the thread that reads the
// stream and the threads that parse it.
//
// Why a queue: when the reading thread filled a whole buffer before the threads parsed it, the
// other threads waited through every read() and split, and a 2-core parse ran on 1.6 cores.
// Now the reader hands each step's images over as it splits them, parses alongside the workers
// while the backlog is longer than `keep_bytes` (help), and reads on. Before the buffer moves,
// drain() parses what is left and waits for the workers: the barrier after which no image in
// the buffer is being read.
//
// Errors: parse() may throw. The error of the image earliest in the file wins, whichever
// thread met it and whenever, so the message does not depend on the timing: after a failure
// the images behind it are skipped, those before it still parsed (one of them may fail
// earlier), and drain() rethrows the earliest.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gnnav::dataset {

class ImageQueue {
 public:
  struct Image {
    size_t begin, end;  // bytes of the reader's buffer
    uint64_t index;     // the image's number in the file
  };
  // parse(thread, image): thread 0 is the caller of help() and drain(), 1 .. threads - 1 the
  // workers, so each thread may own its parser and table.
  using ParseFn = std::function<void(unsigned thread, const Image&)>;

  // Starts threads - 1 workers (none for one thread: help() and drain() then parse it all).
  ImageQueue(unsigned threads, ParseFn parse);
  ~ImageQueue();  // drops the images still waiting; the workers stop after the ones they hold
  ImageQueue(const ImageQueue&) = delete;
  ImageQueue& operator=(const ImageQueue&) = delete;

  void add(const std::vector<Image>& images);
  // Parses on the calling thread while more than keep_bytes of images wait.
  void help(size_t keep_bytes);
  // Parses every image left, waits until no worker holds one, and rethrows the earliest error.
  void drain();
  bool failed() const;

 private:
  static constexpr size_t kTake = 4;  // images a thread takes at once (an image is ~6 kB)
  // Up to kTake waiting images into `out` (false when none wait); the caller holds the lock.
  bool take(std::vector<Image>& out);
  void parse_taken(unsigned thread, const std::vector<Image>& images);
  void work(unsigned thread);

  ParseFn parse_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_, all_idle_;
  std::vector<Image> images_;
  size_t next_ = 0;           // images_[next_ ..] wait
  size_t waiting_bytes_ = 0;  // their bytes
  unsigned busy_ = 0;         // workers parsing images they took
  bool stopping_ = false;
  std::atomic<uint64_t> error_index_{UINT64_MAX};  // written under the lock
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

}  // namespace gnnav::dataset
