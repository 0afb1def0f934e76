#pragma once
// The graded support head (gat_model.h, score_support) as one operation, in cache-sized tiles:
//   hf = drop_c(h_c[candidates]),  ht = drop_t(h_t[targets])      [S, F]
//   z  = ht (*) hf,  r = ReLU(z W1 + b1)                          [S, F], [S, K]
//   out[S, 1] = r w2 + hf w_holder
// with drop(x) = x (*) mask * 1/(1 - p) in training and the identity otherwise.
//
// Why one op: the head runs over every (target, candidate) row of the support lists, 25,539
// rows on thor101, and composed of ten ops each [S, 64] activation went out to memory and back
// (6.5 MB each, past the core's cache): that traffic, not the head's three products, was most
// of thor101's training time. A tile of kSupportTile rows keeps its activations in cache.
//
// The values are those of the composed ops bit for bit. Every step is row-local, and on each
// row the same expressions run: the products' depth is the feature width (one depth block, so
// a row's sums do not depend on the rows beside it), the vector products take rows 8 at a time
// from multiples of 8 (as linear_forward's ranges do), and no tile has a single row where the
// whole had more (Eigen multiplies one row by its matrix-vector kernel, another order).
// tests/train/support_head_kernel_test.cpp holds the op to the composed ops.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gnnav/models/tensor.h"

namespace gnnav::models {

inline constexpr Eigen::Index kSupportTile = 1024;

template <class T>
struct SupportHeadWeights {
  const Matrix<T>& w1;      // [F, K]
  const Matrix<T>& b1;      // [1, K]
  const Matrix<T>& w2;      // [K, 1]
  const Matrix<T>& holder;  // [F, 1]
};

// The same weights as variables of an execution context (gat_model.h).
template <class Var>
struct SupportHeadVars {
  Var w1, b1, w2, holder;
};

// Training's dropout: one byte a row element (1: kept) for each side, both [S, F], and the
// scale of a kept element, 1/(1 - p).
template <class T>
struct SupportDropout {
  const uint8_t* targets = nullptr;
  const uint8_t* candidates = nullptr;
  T keep = 1;
};

// The activations the backward reads, kept whole when training ([S, F], [S, F], [S, K]).
template <class T>
struct SupportActivations {
  Matrix<T> hf, z, r;
};

// One thread's tile buffers (grown once, reused every call).
template <class T>
struct SupportTile {
  Matrix<T> ht, hf, z, r;    // [n, F] x 3, [n, K] (hf, z, r at inference only)
  Matrix<T> together, held;  // [n, 1]: r w2, hf w_holder
  Matrix<T> d_r, d_z, d_hf;  // the backward's (train/support_head_backward.h)
};

// The rows [first, first + n) of the k-th of support_tile_count(rows) tiles: kSupportTile rows
// each, the last one taking a lone remaining row.
Eigen::Index support_tile_count(Eigen::Index rows);
Eigen::Index support_tile_rows(Eigen::Index rows, Eigen::Index k);

// ht (or hf) of rows [first, first + n) into out[n, F]: the gathered rows, dropped out when
// `mask` is given.
template <class T>
void support_gather_tile(T* out, const Matrix<T>& h, const std::vector<int32_t>& idx, const uint8_t* mask, T keep,
                         Eigen::Index first, Eigen::Index n);

// out[S, 1] as above, S = targets.size() = candidates.size(). `dropout` is null at inference;
// `keep`, when given, receives hf, z and r whole for the backward. `tiles`: one a thread.
template <class T>
void support_head_forward(Matrix<T>& out, SupportActivations<T>* keep, const Matrix<T>& h_targets,
                          const Matrix<T>& h_candidates, const std::vector<int32_t>& targets,
                          const std::vector<int32_t>& candidates, const SupportHeadWeights<T>& w,
                          const SupportDropout<T>* dropout, std::vector<SupportTile<T>>& tiles);

// fn(first, n, tiles[thread]) over the tiles of `rows`: on the OpenMP team in a static
// schedule when there are several, inline for one (the robot's queries: a parallel region
// costs more than their tile). Each row is computed alike wherever it falls.
// The threads for_support_tiles runs on (1: the tiles in order, one after the other).
inline int support_tile_threads(Eigen::Index rows) {
  return omp_in_parallel()
             ? 1
             : static_cast<int>(std::clamp<Eigen::Index>(support_tile_count(rows), 1, omp_get_max_threads()));
}

template <class T, class Fn>
void for_support_tiles(Eigen::Index rows, std::vector<SupportTile<T>>& tiles, Fn&& fn) {
  const Eigen::Index count = support_tile_count(rows);
  const int threads = support_tile_threads(rows);
  if (tiles.size() < static_cast<size_t>(threads)) tiles.resize(static_cast<size_t>(threads));
  if (threads == 1) {
    for (Eigen::Index k = 0; k < count; ++k) fn(k * kSupportTile, support_tile_rows(rows, k), tiles[0]);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Eigen::Index k = 0; k < count; ++k)
    fn(k * kSupportTile, support_tile_rows(rows, k), tiles[static_cast<size_t>(omp_get_thread_num())]);
}

}  // namespace gnnav::models
