#pragma once
// Elementwise work over a large tensor, shared by the OpenMP threads. Eigen runs
// coefficient-wise expressions on one thread; over the support head's 1.6 M-element tensors
// that was the serial code the trainer's second thread waited through. An element's result
// does not depend on the range it falls in (no reductions, no exp here: only +, *, max and
// comparisons, which the vectorised body and the scalar tail compute alike), so the values are
// those of one thread, bit for bit.
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace gnnav::models {

inline constexpr Eigen::Index kParallelElements = Eigen::Index{1} << 16;

// fn(begin, count) over [0, n): one contiguous range a thread from `parallel_from` on, else all
// at once.
template <class Fn>
void for_element_ranges(Eigen::Index n, Fn&& fn, Eigen::Index parallel_from = kParallelElements) {
  if (n < parallel_from || omp_get_max_threads() == 1 || omp_in_parallel()) {
    fn(Eigen::Index{0}, n);
    return;
  }
#pragma omp parallel
  {
    const Eigen::Index t = omp_get_thread_num(), k = omp_get_num_threads();
    fn(n * t / k, n * (t + 1) / k - n * t / k);
  }
}

// As for_element_ranges, but every range starts at a multiple of kPacketGranule elements. Over
// an array whose storage is aligned (Eigen's is) a vectorised body then meets exactly the
// packets and the scalar tail it would over the whole array: for Eigen's exp, whose packet and
// scalar paths round differently, the values are the same bit for bit.
inline constexpr Eigen::Index kPacketGranule = 16;
template <class Fn>
void for_packet_ranges(Eigen::Index n, Fn&& fn) {
  if (n < kParallelElements || omp_get_max_threads() == 1 || omp_in_parallel()) {
    fn(Eigen::Index{0}, n);
    return;
  }
  const Eigen::Index granules = (n + kPacketGranule - 1) / kPacketGranule;
#pragma omp parallel
  {
    const Eigen::Index t = omp_get_thread_num(), k = omp_get_num_threads();
    const Eigen::Index first = std::min(n, granules * t / k * kPacketGranule);
    const Eigen::Index last = std::min(n, granules * (t + 1) / k * kPacketGranule);
    fn(first, last - first);
  }
}

// fn(first, count) over the columns [0, cols) of a row-major matrix, one range a thread, every
// range starting at a multiple of kPacketGranule; on the threads when `work` (the elements the
// caller's loop touches) reaches kParallelElements and there are two granules or more. For
// sums down each column (a gradient gathered into a few hundred rows, a bias's gradient) where
// there are too few rows to share: each column's sum keeps its order, and with rows aligned to
// the packet (Eigen's storage with 16 columns or a multiple), each range meets the packets a
// whole row would, so the values are one thread's bit for bit.
template <class Fn>
void for_column_ranges(Eigen::Index cols, Eigen::Index work, Fn&& fn) {
  const Eigen::Index granules = cols / kPacketGranule;
  const bool split = cols % kPacketGranule == 0 && granules >= 2 && work >= kParallelElements &&
                     omp_get_max_threads() > 1 && !omp_in_parallel();
  if (!split) {
    fn(Eigen::Index{0}, cols);
    return;
  }
  const int threads = static_cast<int>(std::min<Eigen::Index>(granules, omp_get_max_threads()));
#pragma omp parallel num_threads(threads)
  {
    const Eigen::Index t = omp_get_thread_num(), k = omp_get_num_threads();
    const Eigen::Index first = granules * t / k * kPacketGranule, last = granules * (t + 1) / k * kPacketGranule;
    fn(first, last - first);
  }
}

// fn(first, count, states[t]) over the rows [0, rows) in tiles of `tile` rows, the tiles shared
// by the OpenMP threads in contiguous runs (a static schedule), thread t always on states[t]:
// per-thread sums then have one order for a given thread count. `states` grows to the team.
// Returns the team size, the states that took part.
template <class State, class Fn>
int for_row_tiles(Eigen::Index rows, Eigen::Index tile, std::vector<State>& states, Fn&& fn) {
  const Eigen::Index tiles = (rows + tile - 1) / tile;
  // At least one thread, even for no rows: num_threads must be positive.
  const int threads =
      omp_in_parallel() ? 1 : static_cast<int>(std::clamp<Eigen::Index>(tiles, 1, std::max(1, omp_get_max_threads())));
  if (states.size() < static_cast<size_t>(threads)) states.resize(static_cast<size_t>(threads));
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (Eigen::Index k = 0; k < tiles; ++k)
    fn(k * tile, std::min(tile, rows - k * tile), states[static_cast<size_t>(omp_get_thread_num())]);
  return threads;
}

// The elements [begin, begin + count) of a matrix, as a flat array.
template <class T>
using FlatArray = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <class T>
using ConstFlatArray = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

}  // namespace gnnav::models
