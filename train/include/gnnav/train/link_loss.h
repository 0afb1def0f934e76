#pragma once
// The link loss with the MLP predictor fused into one pass: mean BCE(MLP(h_u (*) h_v), y) over
// the epoch's pairs, with the predictor's gradients computed in the forward's own tiles.
//
// Why: the loss of a pair depends on that pair's logit alone, and so does d loss / d logit_b =
// d_loss (sigmoid(l_b) - y_b) / B. With d_loss = 1 (the loss is the root, or a term the root
// adds: the trainer's case) each tile knows its logits' gradients as soon as it has its logits,
// while z = h_u (*) h_v and ReLU(z W1 + b1) are still in cache. The separate ops computed the
// tile's z and its product z W1 again in the backward (ops_backward.h, pair_mlp_backward), one of
// the predictor's four [B, 64] x [64, 64] products, the largest cost of an epoch.
//
// The values are those of bce_with_logits(pair_mlp(...)) bit for bit: the same tiles on the same
// threads, the same expressions, the same per-thread sums added in the same order when the
// backward runs. When d_loss is not 1, the backward takes the separate ops' path instead.
#include <array>
#include <cstdint>
#include <vector>

#include "gnnav/models/ops.h"
#include "gnnav/models/tensor.h"
#include "gnnav/train/ops_backward.h"

namespace gnnav::train {

// What the fused forward leaves for its backward.
template <class T>
struct FusedLinkLoss {
  Matrix<T> logits, d_logits;             // [B, 1]; d_logits for d_loss = 1
  std::vector<T> terms;                   // [B] each pair's loss term
  std::vector<PairTileGrads<T>> threads;  // per-thread sums of the gradients for d_loss = 1
  int count = 0;                          // the threads that took part
};

// Returns mean_b BCE(logit_b, y_b) with logit = pair_mlp_forward(x, pairs, w) (models/ops.h),
// and leaves the logits and the gradients' thread sums for d_loss = 1 in `s`.
template <class T>
T pair_mlp_bce_forward(FusedLinkLoss<T>& s, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                       const models::PairMlpWeights<T>& w, const std::vector<float>& y);

// Adds d_loss times the loss's gradients into d (as pair_mlp_backward does, ops_backward.h).
template <class T>
void pair_mlp_bce_backward(const PairMlpGrads<T>& d, FusedLinkLoss<T>& s, const Matrix<T>& x,
                           const std::vector<std::array<int32_t, 2>>& pairs, const models::PairMlpWeights<T>& w,
                           const std::vector<float>& y, T d_loss);

}  // namespace gnnav::train
