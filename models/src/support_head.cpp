#include "gnnav/models/support_head.h"

#include <algorithm>

namespace gnnav::models {

Eigen::Index support_tile_count(Eigen::Index rows) {
  const Eigen::Index count = (rows + kSupportTile - 1) / kSupportTile;
  return rows > 1 && rows % kSupportTile == 1 ? count - 1 : count;
}

Eigen::Index support_tile_rows(Eigen::Index rows, Eigen::Index k) {
  return k + 1 == support_tile_count(rows) ? rows - k * kSupportTile : kSupportTile;
}

template <class T>
void support_gather_tile(Matrix<T>& out, const Matrix<T>& h, const std::vector<int32_t>& idx, const uint8_t* mask,
                         T keep, Eigen::Index first, Eigen::Index n) {
  const Eigen::Index f = h.cols();
  out.resize(n, f);
  for (Eigen::Index b = 0; b < n; ++b) {
    const T* x = h.data() + Eigen::Index{idx[static_cast<size_t>(first + b)]} * f;
    T* o = out.data() + b * f;
    if (mask == nullptr) {
      std::copy(x, x + f, o);
      continue;
    }
    const uint8_t* m = mask + (first + b) * f;  // as dropout_forward: x * (keep * kept)
    for (Eigen::Index c = 0; c < f; ++c) o[c] = x[c] * (keep * static_cast<T>(m[c]));
  }
}

namespace {

// The tile's rows of out, with t.hf, t.z and t.r left for the caller.
template <class T>
void support_tile(Matrix<T>& out, SupportTile<T>& t, const Matrix<T>& h_targets, const Matrix<T>& h_candidates,
                  const std::vector<int32_t>& targets, const std::vector<int32_t>& candidates,
                  const SupportHeadWeights<T>& w, const SupportDropout<T>* d, Eigen::Index first, Eigen::Index n) {
  const T keep = d != nullptr ? d->keep : T(1);
  support_gather_tile(t.hf, h_candidates, candidates, d != nullptr ? d->candidates : nullptr, keep, first, n);
  support_gather_tile(t.ht, h_targets, targets, d != nullptr ? d->targets : nullptr, keep, first, n);
  t.z.resize(n, t.hf.cols());
  t.z.array() = t.ht.array() * t.hf.array();
  // b1 + z W1, the product added onto the bias: (0 + p) + b as linear then bias_add gave, since
  // the product reaches the tile as one sum (ops.cpp, pair_mlp_tile).
  t.r.resize(n, w.w1.cols());
  t.r.rowwise() = w.b1.row(0);
  t.r.noalias() += t.z * w.w1;
  t.r = t.r.cwiseMax(T(0));
  // The two vector products, then their sum (add_forward).
  t.together.resize(n, 1);
  t.together.noalias() = t.r * w.w2;
  t.held.resize(n, 1);
  t.held.noalias() = t.hf * w.holder;
  out.middleRows(first, n) = t.together + t.held;
}

}  // namespace

template <class T>
void support_head_forward(Matrix<T>& out, SupportActivations<T>* keep, const Matrix<T>& h_targets,
                          const Matrix<T>& h_candidates, const std::vector<int32_t>& targets,
                          const std::vector<int32_t>& candidates, const SupportHeadWeights<T>& w,
                          const SupportDropout<T>* dropout, std::vector<SupportTile<T>>& tiles) {
  const auto rows = static_cast<Eigen::Index>(targets.size());
  out.resize(rows, 1);
  if (keep != nullptr) {
    keep->hf.resize(rows, h_candidates.cols());
    keep->z.resize(rows, h_candidates.cols());
    keep->r.resize(rows, w.w1.cols());
  }
  for_support_tiles(rows, tiles, [&](Eigen::Index first, Eigen::Index n, SupportTile<T>& t) {
    support_tile(out, t, h_targets, h_candidates, targets, candidates, w, dropout, first, n);
    if (keep == nullptr) return;
    keep->hf.middleRows(first, n) = t.hf;
    keep->z.middleRows(first, n) = t.z;
    keep->r.middleRows(first, n) = t.r;
  });
}

#define GNNAV_INSTANTIATE_SUPPORT_HEAD(T)                                                                            \
  template void support_gather_tile<T>(Matrix<T>&, const Matrix<T>&, const std::vector<int32_t>&, const uint8_t*, T, \
                                       Eigen::Index, Eigen::Index);                                                  \
  template void support_head_forward<T>(Matrix<T>&, SupportActivations<T>*, const Matrix<T>&, const Matrix<T>&,      \
                                        const std::vector<int32_t>&, const std::vector<int32_t>&,                    \
                                        const SupportHeadWeights<T>&, const SupportDropout<T>*,                      \
                                        std::vector<SupportTile<T>>&);
GNNAV_INSTANTIATE_SUPPORT_HEAD(float)
GNNAV_INSTANTIATE_SUPPORT_HEAD(double)
#undef GNNAV_INSTANTIATE_SUPPORT_HEAD

}  // namespace gnnav::models
