#pragma once
// The gradients of models::support_head_forward (models/support_head.h) from d_out[S, 1]:
//   d_r = d_out w2^T,  d_pre = d_r (*) [r > 0],  d_z = d_pre W1^T,
//   d_hf = d_out w_holder^T + d_z (*) ht,  d_ht = d_z (*) hf,
//   then each side through its dropout and back to its gathered rows,
//   d_W1 += z^T d_pre,  d_b1 += colsum(d_pre),  d_w2 += r^T d_out,  d_w_holder += hf^T d_out.
// The row-local part runs in the forward's tiles (ht is gathered again: a gather from a few
// hundred rows costs less than keeping [S, F]); the sums over rows run on the whole, as the
// composed ops' backward halves (ops_backward.h) do, so each sum keeps its order and the
// gradients are theirs bit for bit.
#include <cstdint>
#include <vector>

#include "gnnav/models/support_head.h"
#include "gnnav/train/ops_backward.h"

namespace gnnav::train {

// Where the gradients go (null: not needed). The two encodings may be one matrix.
template <class T>
struct SupportHeadGrads {
  Matrix<T>* h_targets = nullptr;
  Matrix<T>* h_candidates = nullptr;
  Matrix<T>* w1 = nullptr;
  Matrix<T>* b1 = nullptr;
  Matrix<T>* w2 = nullptr;
  Matrix<T>* holder = nullptr;
};

// What one use of the head keeps between its forward and its backward (reused every epoch).
template <class T>
struct SupportHeadState {
  models::SupportActivations<T> acts;
  PairIndex targets, candidates;       // each side's rows by encoding row, for the gathers' sums
  Matrix<T> d_out, d_pre, d_ht, d_hf;  // [S, 1], [S, K], [S, F], [S, F]
};

// Adds the gradients of sum(out (*) d_out) into d.
template <class T>
void support_head_backward(const SupportHeadGrads<T>& d, SupportHeadState<T>& s, const Matrix<T>& d_out,
                           const Matrix<T>& h_targets, const std::vector<int32_t>& targets,
                           const models::SupportHeadWeights<T>& w, const models::SupportDropout<T>* dropout,
                           std::vector<models::SupportTile<T>>& tiles);

}  // namespace gnnav::train
