#include "gnnav/train/link_loss.h"

#include <algorithm>

#include "gnnav/models/element_ranges.h"

namespace gnnav::train {

namespace {

// The tile's logits, loss terms and logit gradients (for d_loss = 1), then its share of the
// predictor's gradients while its activations are in cache.
template <class T>
void fused_tile(FusedLinkLoss<T>& s, PairTileGrads<T>& t, const Matrix<T>& x,
                const std::vector<std::array<int32_t, 2>>& pairs, const models::PairMlpWeights<T>& w,
                const std::vector<float>& y, Eigen::Index first, Eigen::Index n) {
  models::pair_mlp_tile(t.tile, x, pairs, first, n, w);
  t.tile.pre = t.tile.pre.cwiseMax(T(0));  // as pair_mlp_forward: the hidden layer
  s.logits.middleRows(first, n).noalias() = t.tile.pre * w.w2;
  s.logits.middleRows(first, n).array() += w.b2(0, 0);
  const T scale = T(1) / static_cast<T>(s.logits.rows());
  for (Eigen::Index b = first; b < first + n; ++b) {
    const T v = s.logits(b, 0);
    const float yb = y[static_cast<size_t>(b)];
    s.terms[static_cast<size_t>(b)] = models::bce_term(v, yb);
    s.d_logits(b, 0) = bce_logit_gradient(v, yb, scale);
  }
  pair_mlp_tile_gradients(t, s.d_logits, x, pairs, first, n, w);
}

}  // namespace

template <class T>
T pair_mlp_bce_forward(FusedLinkLoss<T>& s, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                       const models::PairMlpWeights<T>& w, const std::vector<float>& y) {
  const auto rows = static_cast<Eigen::Index>(pairs.size());
  s.logits.resize(rows, 1);
  s.d_logits.resize(rows, 1);
  s.terms.resize(pairs.size());
  zero_pair_mlp_sums(s.threads, x, w);
  s.count = models::for_row_tiles(
      rows, models::kPairTile, s.threads,
      [&](Eigen::Index first, Eigen::Index n, PairTileGrads<T>& t) { fused_tile(s, t, x, pairs, w, y, first, n); });
  return models::mean_in_order(s.terms.data(), rows);
}

template <class T>
void pair_mlp_bce_backward(const PairMlpGrads<T>& d, FusedLinkLoss<T>& s, const Matrix<T>& x,
                           const std::vector<std::array<int32_t, 2>>& pairs, const models::PairMlpWeights<T>& w,
                           const std::vector<float>& y, T d_loss) {
  if (d_loss == T(1)) {
    add_pair_mlp_sums(d, s.threads, s.count, x, w);
    return;
  }
  s.d_logits.setZero();
  bce_with_logits_backward(s.d_logits, s.logits, y, d_loss);
  pair_mlp_backward(d, s.d_logits, x, pairs, w, s.threads);
}

#define GNNAV_INSTANTIATE_LINK_LOSS(T)                                                                                 \
  template T pair_mlp_bce_forward<T>(FusedLinkLoss<T>&, const Matrix<T>&, const std::vector<std::array<int32_t, 2>>&,  \
                                     const models::PairMlpWeights<T>&, const std::vector<float>&);                     \
  template void pair_mlp_bce_backward<T>(const PairMlpGrads<T>&, FusedLinkLoss<T>&, const Matrix<T>&,                  \
                                         const std::vector<std::array<int32_t, 2>>&, const models::PairMlpWeights<T>&, \
                                         const std::vector<float>&, T);
GNNAV_INSTANTIATE_LINK_LOSS(float)
GNNAV_INSTANTIATE_LINK_LOSS(double)
#undef GNNAV_INSTANTIATE_LINK_LOSS

}  // namespace gnnav::train
