#pragma once
// Asking the cache for a row a few steps before it is read. The predictor's backward scatters
// rows of 64 floats into tables of N x 64 (1.3 MB at the benchmark's 5,000 categories, more than
// a core's L2), in an order the hardware prefetcher cannot guess: a row requested a few
// iterations ahead arrives while the current one is computed (its samples fell by a quarter). A
// prefetch changes no value. The GAT's gathers (aggregate_forward, pair_mlp_tile) gained
// nothing from it: their loops had enough independent loads in flight already.
#include <Eigen/Core>

namespace gnnav::models {

// How many iterations ahead the loops here ask for their rows: enough to cover a miss to L3
// (about 40 ns) at a few nanoseconds an iteration, few enough that the rows are not evicted.
inline constexpr Eigen::Index kPrefetchAhead = 6;

// Every 64-byte line of `count` elements from `row`, for reading (kWrite false) or for a
// read-modify-write (kWrite true).
template <bool kWrite = false, class T>
inline void prefetch_row(const T* row, Eigen::Index count) {
  const char* p = reinterpret_cast<const char*>(row);
  const auto bytes = count * static_cast<Eigen::Index>(sizeof(T));
  for (Eigen::Index line = 0; line < bytes; line += 64) __builtin_prefetch(p + line, kWrite ? 1 : 0);
}

}  // namespace gnnav::models
