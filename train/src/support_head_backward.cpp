#include "gnnav/train/support_head_backward.h"

namespace gnnav::train {

namespace {

// out = g * (keep * kept) over n elements (dropout_backward), or g itself without dropout.
template <class T, class Out>
void through_dropout(Out&& out, const Matrix<T>& g, const uint8_t* kept, T keep) {
  if (kept == nullptr) {
    out = g;
    return;
  }
  // A plain loop, which the compiler vectorises (Eigen has no packet cast from bytes).
  T* o = out.data();
  const T* x = g.data();
  for (Eigen::Index i = 0; i < g.size(); ++i) o[i] = x[i] * (keep * static_cast<T>(kept[i]));
}

// The row-local gradients of rows [first, first + n) into s.d_pre, s.d_ht and s.d_hf. Each
// step is the composed ops' expression: the vector products' gradients onto zeroed buffers,
// as the tape's zero-filled gradients gave, and d_hf's two contributions in the same order.
// With `d_h_targets` (the tiles in order on one thread) the targets' rows are added into it
// here instead of into s.d_ht: gather_rows_backward adds them in row order too, and nothing
// else touches that gradient before the candidates' rows, added after every tile.
template <class T>
void support_tile_gradients(SupportHeadState<T>& s, models::SupportTile<T>& t, const Matrix<T>& h_targets,
                            const std::vector<int32_t>& targets, const models::SupportHeadWeights<T>& w,
                            const models::SupportDropout<T>* d, Matrix<T>* d_h_targets, Eigen::Index first,
                            Eigen::Index n) {
  const auto g = s.d_out.middleRows(first, n);
  t.d_r.setZero(n, w.w1.cols());
  t.d_r.noalias() += g * w.w2.transpose();
  auto d_pre = s.d_pre.middleRows(first, n);
  d_pre.array() = (s.acts.r.middleRows(first, n).array() > T(0)).select(t.d_r.array(), T(0));
  t.d_z.noalias() = d_pre * w.w1.transpose();
  const T keep = d != nullptr ? d->keep : T(1);
  t.ht.resize(n, h_targets.cols());
  models::support_gather_tile(t.ht.data(), h_targets, targets, d != nullptr ? d->targets : nullptr, keep, first, n);
  t.d_hf.setZero(n, t.d_z.cols());
  t.d_hf.noalias() += g * w.holder.transpose();
  t.d_hf.array() += t.d_z.array() * t.ht.array();
  t.ht.array() = t.d_z.array() * s.acts.hf.middleRows(first, n).array();  // now d_ht before its dropout
  const Eigen::Index f = t.d_z.cols();
  const uint8_t* kept_t = d != nullptr ? d->targets + first * f : nullptr;
  if (d_h_targets != nullptr) {
    through_dropout(t.ht, t.ht, kept_t, keep);
    for (Eigen::Index b = 0; b < n; ++b) d_h_targets->row(targets[static_cast<size_t>(first + b)]) += t.ht.row(b);
  } else {
    through_dropout(s.d_ht.middleRows(first, n), t.ht, kept_t, keep);
  }
  through_dropout(s.d_hf.middleRows(first, n), t.d_hf, d != nullptr ? d->candidates + first * f : nullptr, keep);
}

}  // namespace

template <class T>
void support_head_backward(const SupportHeadGrads<T>& d, SupportHeadState<T>& s, const Matrix<T>& d_out,
                           const Matrix<T>& h_targets, const std::vector<int32_t>& targets,
                           const models::SupportHeadWeights<T>& w, const models::SupportDropout<T>* dropout,
                           std::vector<models::SupportTile<T>>& tiles) {
  const Eigen::Index rows = d_out.rows(), f = s.acts.hf.cols();
  s.d_out = d_out.array() + T(0);  // each branch of the head's final add: 0 + d_out, as the tape's
  s.d_pre.resize(rows, w.w1.cols());
  s.d_hf.resize(rows, f);
  // On one thread the targets' gradients go straight into theirs (support_tile_gradients).
  Matrix<T>* in_tiles = models::support_tile_threads(rows) == 1 ? d.h_targets : nullptr;
  if (in_tiles == nullptr) s.d_ht.resize(rows, f);
  models::for_support_tiles(rows, tiles, [&](Eigen::Index first, Eigen::Index n, models::SupportTile<T>& t) {
    support_tile_gradients(s, t, h_targets, targets, w, dropout, in_tiles, first, n);
  });
  // The sums over rows, whole, in the composed backward's order.
  if (d.holder != nullptr) linear_backward<T>(nullptr, d.holder, s.d_out, s.acts.hf, w.holder);
  if (d.w2 != nullptr) linear_backward<T>(nullptr, d.w2, s.d_out, s.acts.r, w.w2);
  if (d.b1 != nullptr) bias_add_backward<T>(nullptr, d.b1, s.d_pre, Into::kAdd);
  if (d.w1 != nullptr) linear_backward<T>(nullptr, d.w1, s.d_pre, s.acts.z, w.w1);
  if (d.h_targets != nullptr && in_tiles == nullptr) gather_rows_backward(*d.h_targets, s.d_ht, s.targets);
  if (d.h_candidates != nullptr) gather_rows_backward(*d.h_candidates, s.d_hf, s.candidates);
}

#define GNNAV_INSTANTIATE_SUPPORT_HEAD_BACKWARD(T)                                                               \
  template void support_head_backward<T>(const SupportHeadGrads<T>&, SupportHeadState<T>&, const Matrix<T>&,     \
                                         const Matrix<T>&, const std::vector<int32_t>&,                          \
                                         const models::SupportHeadWeights<T>&, const models::SupportDropout<T>*, \
                                         std::vector<models::SupportTile<T>>&);
GNNAV_INSTANTIATE_SUPPORT_HEAD_BACKWARD(float)
GNNAV_INSTANTIATE_SUPPORT_HEAD_BACKWARD(double)
#undef GNNAV_INSTANTIATE_SUPPORT_HEAD_BACKWARD

}  // namespace gnnav::train
