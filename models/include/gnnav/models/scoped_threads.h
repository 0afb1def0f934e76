#pragma once
// The calling thread's OpenMP thread count (which Eigen's GEMM also follows) for a scope, and the
// caller's own setting back afterwards. OpenMP keeps the count per thread, so other threads
// are not touched.
#include <omp.h>

namespace gnnav::models {

class ScopedThreads {
 public:
  explicit ScopedThreads(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads < 1 ? 1 : threads);
  }
  ~ScopedThreads() { omp_set_num_threads(saved_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

}  // namespace gnnav::models
