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
void support_gather_tile(T* out, const Matrix<T>& h, const std::vector<int32_t>& idx, const uint8_t* mask, T keep,
                         Eigen::Index first, Eigen::Index n) {
  const Eigen::Index f = h.cols();
  for (Eigen::Index b = 0; b < n; ++b) {
    const T* x = h.data() + Eigen::Index{idx[static_cast<size_t>(first + b)]} * f;
    T* o = out + b * f;
    if (mask == nullptr) {
      std::copy(x, x + f, o);
      continue;
    }
    const uint8_t* m = mask + (first + b) * f;  // as dropout_forward: x * (keep * kept)
    for (Eigen::Index c = 0; c < f; ++c) o[c] = x[c] * (keep * static_cast<T>(m[c]));
  }
}

namespace {

// Where a tile's hf, z and r go: into the kept activations' rows when training keeps them (no
// copy), else into the tile's own buffers.
template <class T>
struct TileViews {
  MatrixMap<T> hf, z, r;
};

template <class T>
TileViews<T> tile_views(SupportTile<T>& t, SupportActivations<T>* keep, Eigen::Index first, Eigen::Index n,
                        Eigen::Index f, Eigen::Index k) {
  if (keep != nullptr)
    return {MatrixMap<T>(keep->hf.data() + first * f, n, f), MatrixMap<T>(keep->z.data() + first * f, n, f),
            MatrixMap<T>(keep->r.data() + first * k, n, k)};
  t.hf.resize(n, f);
  t.z.resize(n, f);
  t.r.resize(n, k);
  return {MatrixMap<T>(t.hf.data(), n, f), MatrixMap<T>(t.z.data(), n, f), MatrixMap<T>(t.r.data(), n, k)};
}

// The tile's rows of out, with its hf, z and r in `v`.
template <class T>
void support_tile(Matrix<T>& out, SupportTile<T>& t, TileViews<T> v, const Matrix<T>& h_targets,
                  const Matrix<T>& h_candidates, const std::vector<int32_t>& targets,
                  const std::vector<int32_t>& candidates, const SupportHeadWeights<T>& w, const SupportDropout<T>* d,
                  Eigen::Index first, Eigen::Index n) {
  const T keep = d != nullptr ? d->keep : T(1);
  support_gather_tile(v.hf.data(), h_candidates, candidates, d != nullptr ? d->candidates : nullptr, keep, first, n);
  t.ht.resize(n, h_targets.cols());
  support_gather_tile(t.ht.data(), h_targets, targets, d != nullptr ? d->targets : nullptr, keep, first, n);
  v.z.array() = t.ht.array() * v.hf.array();
  // b1 + z W1, the product added onto the bias: (0 + p) + b as linear then bias_add gave, since
  // the product reaches the tile as one sum (ops.cpp, pair_mlp_tile).
  v.r.rowwise() = w.b1.row(0);
  v.r.noalias() += v.z * w.w1;
  v.r = v.r.cwiseMax(T(0));
  // The two vector products, then their sum (add_forward).
  t.together.resize(n, 1);
  t.together.noalias() = v.r * w.w2;
  t.held.resize(n, 1);
  t.held.noalias() = v.hf * w.holder;
  out.middleRows(first, n) = t.together + t.held;
}

}  // namespace

template <class T>
void support_head_forward(Matrix<T>& out, SupportActivations<T>* keep, const Matrix<T>& h_targets,
                          const Matrix<T>& h_candidates, const std::vector<int32_t>& targets,
                          const std::vector<int32_t>& candidates, const SupportHeadWeights<T>& w,
                          const SupportDropout<T>* dropout, std::vector<SupportTile<T>>& tiles) {
  const auto rows = static_cast<Eigen::Index>(targets.size());
  const Eigen::Index f = h_candidates.cols(), k = w.w1.cols();
  out.resize(rows, 1);
  if (keep != nullptr) {
    keep->hf.resize(rows, f);
    keep->z.resize(rows, f);
    keep->r.resize(rows, k);
  }
  for_support_tiles(rows, tiles, [&](Eigen::Index first, Eigen::Index n, SupportTile<T>& t) {
    support_tile(out, t, tile_views(t, keep, first, n, f, k), h_targets, h_candidates, targets, candidates, w, dropout,
                 first, n);
  });
}

#define GNNAV_INSTANTIATE_SUPPORT_HEAD(T)                                                                       \
  template void support_gather_tile<T>(T*, const Matrix<T>&, const std::vector<int32_t>&, const uint8_t*, T,    \
                                       Eigen::Index, Eigen::Index);                                             \
  template void support_head_forward<T>(Matrix<T>&, SupportActivations<T>*, const Matrix<T>&, const Matrix<T>&, \
                                        const std::vector<int32_t>&, const std::vector<int32_t>&,               \
                                        const SupportHeadWeights<T>&, const SupportDropout<T>*,                 \
                                        std::vector<SupportTile<T>>&);
GNNAV_INSTANTIATE_SUPPORT_HEAD(float)
GNNAV_INSTANTIATE_SUPPORT_HEAD(double)
#undef GNNAV_INSTANTIATE_SUPPORT_HEAD

}  // namespace gnnav::models
