#include "gnnav/models/ops.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gnnav/models/element_ranges.h"
#include "gnnav/models/weighted_heads.h"

namespace gnnav::models {
namespace {

// body(i) for every row i in [0, n): on the OpenMP team when there are many rows, inline
// otherwise. A region with if(false) still goes through libgomp and cost the robot's query a
// tenth of its time. Each row is written by one thread, so results do not depend on it.
template <class Body>
inline void for_rows(Eigen::Index n, Body&& body) {
  if (n > kParallelRows) {
#pragma omp parallel for schedule(dynamic, 64)
    for (Eigen::Index i = 0; i < n; ++i) body(i);
  } else {
    for (Eigen::Index i = 0; i < n; ++i) body(i);
  }
}

// A contiguous run of a row, for Eigen's vectorised reductions (a plain loop summing in
// order cannot be vectorised without -ffast-math).
template <class T>
using RowMap = Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>;

}  // namespace

template <class T>
void linear_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& W) {
  if (W.cols() != 1 || in.size() < kParallelElements) {
    out.noalias() = in * W;  // Eigen's GEMM shares itself across the threads
    return;
  }
  // A matrix times a vector (the predictor's last layer): Eigen's GEMV runs on one thread, so
  // whole blocks of 8 rows go to each. Its kernel takes rows 8 at a time from the first, so
  // with every range starting at a multiple of 8 each row's dot product is summed as before.
  out.resize(in.rows(), 1);
  const Eigen::Index blocks = (in.rows() + 7) / 8;
  for_element_ranges(
      blocks,
      [&](Eigen::Index b, Eigen::Index n) {
        const Eigen::Index first = 8 * b, rows = std::min(in.rows(), 8 * (b + n)) - first;
        out.middleRows(first, rows).noalias() = in.middleRows(first, rows) * W;
      },
      kParallelElements / 8 / std::max<Eigen::Index>(1, in.cols()));
}

template <class T>
void bias_add_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& b) {
  out.resize(in.rows(), in.cols());
  // One pass, not a copy and then an add; whole rows to a thread.
  for_element_ranges(
      in.rows(),
      [&](Eigen::Index r, Eigen::Index n) { out.middleRows(r, n) = in.middleRows(r, n).rowwise() + b.row(0); },
      kParallelElements / std::max<Eigen::Index>(1, in.cols()));
}

template <class T>
void attention_scores_forward(Matrix<T>& s, const Matrix<T>& h, const Matrix<T>& a) {
  const Eigen::Index n = h.rows(), heads = a.rows(), f = a.cols();
  s.resize(n, heads);
  for_rows(n, [&](Eigen::Index i) {
    const T* hi = h.data() + i * h.cols();
    if (f == 8) {  // the first layer's shape: fixed-size dots
      using Fixed = Eigen::Map<const Eigen::Matrix<T, 1, 8>>;
      for (Eigen::Index k = 0; k < heads; ++k) s(i, k) = Fixed(hi + k * 8).dot(Fixed(a.data() + k * 8));
    } else {
      for (Eigen::Index k = 0; k < heads; ++k) s(i, k) = RowMap<T>(hi + k * f, f).dot(RowMap<T>(a.data() + k * f, f));
    }
  });
}

namespace {

// edge_scores_forward with kH heads fixed (0: s_src's width); the first layer's 8 make one
// vector add an edge.
template <int kH, class T>
void add_edge_scores(Matrix<T>& e, const Matrix<T>& s_src, const Matrix<T>& s_dst, const MessageGraph& g) {
  const Eigen::Index heads = kH > 0 ? kH : s_src.cols();
  for_rows(g.num_edges(), [&](Eigen::Index k) {
    const T* a = s_src.data() + static_cast<Eigen::Index>(g.src[k]) * heads;
    const T* b = s_dst.data() + static_cast<Eigen::Index>(g.dst[k]) * heads;
    T* o = e.data() + k * heads;
    for (Eigen::Index h = 0; h < heads; ++h) o[h] = a[h] + b[h];
  });
}

}  // namespace

template <class T>
void edge_scores_forward(Matrix<T>& e, const Matrix<T>& s_src, const Matrix<T>& s_dst, const MessageGraph& g) {
  e.resize(g.num_edges(), s_src.cols());
  if (s_src.cols() == 8)
    add_edge_scores<8>(e, s_src, s_dst, g);
  else
    add_edge_scores<0>(e, s_src, s_dst, g);
}

template <class T>
void leaky_relu_forward(Matrix<T>& out, const Matrix<T>& in, T slope) {
  // For a slope in [0, 1] (ModelConfig checks it), max(x, slope x) is the same function and
  // vectorises; a lambda through unaryExpr does not.
  // Elementwise, so split across the threads with the same values (the attention's edge scores
  // are 4.8 M elements on the benchmark graph, serial while the other thread waited).
  out.resize(in.rows(), in.cols());
  const bool as_max = slope >= T(0) && slope <= T(1);
  for_element_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    const auto x = ConstFlatArray<T>(in.data() + b, n);
    if (as_max)
      FlatArray<T>(out.data() + b, n) = x.max(slope * x);
    else
      FlatArray<T>(out.data() + b, n) = x.unaryExpr([slope](T v) { return v > T(0) ? v : slope * v; });
  });
}

// The softmax of one destination's incoming edges, rows [first, last) of width `heads`, after
// exp: normalise each column. kH > 0 fixes the width at compile time (the default layers have
// 8 and 1 heads) so the per-head loops unroll; kH = 0 walks any width in chunks of 16.
template <int kH, class T>
inline void subtract_column_max(T* first, T* last, Eigen::Index heads) {
  constexpr Eigen::Index kChunk = kH > 0 ? kH : 16;
  for (Eigen::Index h0 = 0; h0 < heads; h0 += kChunk) {
    const Eigen::Index n = kH > 0 ? kH : std::min(kChunk, heads - h0);
    T mx[kChunk];
    for (Eigen::Index j = 0; j < n; ++j) mx[j] = -std::numeric_limits<T>::infinity();
    for (T* r = first + h0; r < last; r += heads)
      for (Eigen::Index j = 0; j < n; ++j) mx[j] = std::max(mx[j], r[j]);
    for (T* r = first + h0; r < last; r += heads)
      for (Eigen::Index j = 0; j < n; ++j) r[j] -= mx[j];
  }
}
template <int kH, class T>
inline void normalise_columns(T* first, T* last, Eigen::Index heads) {
  constexpr Eigen::Index kChunk = kH > 0 ? kH : 16;
  for (Eigen::Index h0 = 0; h0 < heads; h0 += kChunk) {
    const Eigen::Index n = kH > 0 ? kH : std::min(kChunk, heads - h0);
    T sum[kChunk];
    for (Eigen::Index j = 0; j < n; ++j) sum[j] = T(0);
    for (T* r = first + h0; r < last; r += heads)
      for (Eigen::Index j = 0; j < n; ++j) sum[j] += r[j];
    for (Eigen::Index j = 0; j < n; ++j) sum[j] = T(1) / sum[j];
    for (T* r = first + h0; r < last; r += heads)
      for (Eigen::Index j = 0; j < n; ++j) r[j] *= sum[j];
  }
}

template <class T>
void edge_softmax_forward(Matrix<T>& alpha, const Matrix<T>& e, const MessageGraph& g) {
  const Eigen::Index heads = e.cols();
  alpha.resize(e.rows(), heads);
  // A copy on the threads (the first layer's scores are 19 MB on the benchmark graph).
  for_element_ranges(e.size(), [&](Eigen::Index b, Eigen::Index n) {
    FlatArray<T>(alpha.data() + b, n) = ConstFlatArray<T>(e.data() + b, n);
  });
  // Subtract each destination's maximum per head, exponentiate the whole matrix in one
  // contiguous pass (Eigen vectorises exp there, not inside per-node loops), then normalise.
  // A node's incoming edges are consecutive rows, so every access is contiguous.
  T* data = alpha.data();
  auto rows_of = [&](Eigen::Index i, T*& first, T*& last) {
    first = data + static_cast<Eigen::Index>(g.dst_begin[i]) * heads;
    last = data + static_cast<Eigen::Index>(g.dst_begin[i + 1]) * heads;
  };
  for_rows(g.num_nodes, [&](Eigen::Index i) {
    T *first, *last;
    rows_of(i, first, last);
    if (heads == 1)
      subtract_column_max<1>(first, last, heads);
    else if (heads == 8)
      subtract_column_max<8>(first, last, heads);
    else
      subtract_column_max<0>(first, last, heads);
  });
  T* flat = alpha.data();
  for_packet_ranges(alpha.size(), [&](Eigen::Index b, Eigen::Index n) {
    FlatArray<T>(flat + b, n) = ConstFlatArray<T>(flat + b, n).exp();
  });
  for_rows(g.num_nodes, [&](Eigen::Index i) {
    T *first, *last;
    rows_of(i, first, last);
    if (heads == 1)
      normalise_columns<1>(first, last, heads);
    else if (heads == 8)
      normalise_columns<8>(first, last, heads);
    else
      normalise_columns<0>(first, last, heads);
  });
}

template <class T>
void aggregate_forward(Matrix<T>& out, const Matrix<T>& alpha, const Matrix<T>& x, const MessageGraph& g) {
  const Eigen::Index heads = alpha.cols(), f = x.cols() / heads, cols = x.cols();
  // The default layers' shapes sum each destination in registers (sum_weighted_heads); their
  // values are those of the general loop below, which adds into a zeroed row.
  if ((heads == 8 && f == 8) || (heads == 1 && f == 64)) {
    out.resize(g.num_nodes, cols);
    const auto* src = g.src.data();
    for_rows(g.num_nodes, [&, src](Eigen::Index i) {
      T* o = out.data() + i * cols;
      if (heads == 8)
        sum_weighted_heads<8, 8>(o, x.data(), cols, src, alpha.data(), g.dst_begin[i], g.dst_begin[i + 1]);
      else
        sum_weighted_heads<1, 64>(o, x.data(), cols, src, alpha.data(), g.dst_begin[i], g.dst_begin[i + 1]);
    });
    return;
  }
  out.setZero(g.num_nodes, cols);
  // Plain pointer loops: the inner loop over one head's F features is contiguous in both rows
  // and the compiler vectorises it; Eigen's dynamic segments cost more than the arithmetic
  // at the robot's sizes (F = 8).
  for_rows(g.num_nodes, [&](Eigen::Index i) {
    T* o = out.data() + i * cols;
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k) {
      const T* xs = x.data() + static_cast<Eigen::Index>(g.src[k]) * cols;
      const T* a = alpha.data() + static_cast<Eigen::Index>(k) * heads;
      add_weighted_heads(o, xs, a, heads, f);
    }
  });
}

template <class T>
void head_mean_forward(Matrix<T>& out, const Matrix<T>& in, int heads) {
  const Eigen::Index f = in.cols() / heads;
  out = in.leftCols(f);
  for (int h = 1; h < heads; ++h) out += in.middleCols(h * f, f);
  out *= T(1) / static_cast<T>(heads);
}

template <class T>
void elu_forward(Matrix<T>& out, const Matrix<T>& in) {
  // exp(x) - 1 through Eigen's vectorised exp rather than std::expm1 per element (Eigen has
  // no packet expm1 for float here): the scalar call was a tenth of the robot's query time,
  // and for x <= 0 the absolute error of exp(x) - 1 stays below one float ulp of 1.
  // Written as max(x, 0) + exp(min(x, 0)) - 1 because Eigen's select() is not vectorised.
  // On the threads for large inputs, in packet-aligned ranges: Eigen's exp rounds differently
  // in its packet and scalar paths, and these ranges meet the whole array's (element_ranges.h).
  out.resize(in.rows(), in.cols());
  for_packet_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    const ConstFlatArray<T> x(in.data() + b, n);
    FlatArray<T>(out.data() + b, n) = x.max(T(0)) + (x.min(T(0)).exp() - T(1));
  });
}

template <class T>
void relu_forward(Matrix<T>& out, const Matrix<T>& in) {
  out.resize(in.rows(), in.cols());
  for_element_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    FlatArray<T>(out.data() + b, n) = ConstFlatArray<T>(in.data() + b, n).max(T(0));
  });
}

template <class T>
void dropout_forward(Matrix<T>& out, const Matrix<T>& in, const std::vector<uint8_t>& kept, T keep) {
  out.resize(in.rows(), in.cols());
  const T* x = in.data();
  T* o = out.data();
  for_element_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    for (Eigen::Index i = b; i < b + n; ++i) o[i] = x[i] * (keep * static_cast<T>(kept[static_cast<size_t>(i)]));
  });
}

template <class T>
void concat_columns_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b) {
  out.resize(a.rows(), a.cols() + b.cols());
  out << a, b;
}

template <class T>
void gather_rows_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<int32_t>& idx) {
  out.resize(static_cast<Eigen::Index>(idx.size()), x.cols());
  for_rows(static_cast<Eigen::Index>(idx.size()), [&](Eigen::Index b) { out.row(b) = x.row(idx[b]); });
}

template <class T>
void gather_hadamard_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs) {
  out.resize(static_cast<Eigen::Index>(pairs.size()), x.cols());
  const Eigen::Index f = x.cols();
  for_rows(static_cast<Eigen::Index>(pairs.size()), [&](Eigen::Index b) {
    const T* u = x.data() + static_cast<Eigen::Index>(pairs[b][0]) * f;
    const T* v = x.data() + static_cast<Eigen::Index>(pairs[b][1]) * f;
    T* o = out.data() + b * f;
    for (Eigen::Index c = 0; c < f; ++c) o[c] = u[c] * v[c];
  });
}

template <class T>
void pair_mlp_tile(PairTile<T>& tile, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                   Eigen::Index first, Eigen::Index n, const PairMlpWeights<T>& w) {
  const Eigen::Index f = x.cols();
  tile.z.resize(n, f);
  for (Eigen::Index b = 0; b < n; ++b) {
    const auto& [u, v] = pairs[static_cast<size_t>(first + b)];
    FlatArray<T>(tile.z.data() + b * f, f) =
        ConstFlatArray<T>(x.data() + Eigen::Index{u} * f, f) * ConstFlatArray<T>(x.data() + Eigen::Index{v} * f, f);
  }
  // b1 + z W1, the product added onto the bias: Eigen's `=` would zero the tile first and the
  // bias be added after, and (0 + p) + b is b + p exactly (one depth block at 64, so the
  // product reaches the tile as one sum). One thread's product: Eigen does not nest its threads.
  tile.pre.resize(n, w.w1.cols());
  tile.pre.rowwise() = w.b1.row(0);
  tile.pre.noalias() += tile.z * w.w1;
}

template <class T>
void pair_mlp_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                      const PairMlpWeights<T>& w, std::vector<PairTile<T>>& tiles) {
  out.resize(static_cast<Eigen::Index>(pairs.size()), 1);
  for_row_tiles(out.rows(), kPairTile, tiles, [&](Eigen::Index first, Eigen::Index n, PairTile<T>& tile) {
    pair_mlp_tile(tile, x, pairs, first, n, w);
    tile.pre = tile.pre.cwiseMax(T(0));  // ReLU in place: the tile's hidden layer
    out.middleRows(first, n).noalias() = tile.pre * w.w2;
    out.middleRows(first, n).array() += w.b2(0, 0);
  });
}

template <class T>
void row_sum_forward(Matrix<T>& out, const Matrix<T>& in) {
  out = in.rowwise().sum();
}

template <class T>
void bce_with_logits_forward(Matrix<T>& loss, const Matrix<T>& z, const std::vector<float>& y) {
  // Each pair's term on the threads (an exp and a log1p each: the benchmark graph's 510,000
  // pairs took 5 ms an epoch on one core while the other waited), then the terms summed on one
  // thread in order, as the single loop did, so the loss is the same bit for bit. The buffer
  // is kept (per thread), so an epoch allocates nothing.
  thread_local std::vector<T> kept;
  kept.resize(static_cast<size_t>(z.rows()));
  T* terms = kept.data();  // this thread's buffer: inside the region `kept` would name each thread's own
  for_element_ranges(z.rows(), [&](Eigen::Index first, Eigen::Index n) {
    for (Eigen::Index b = first; b < first + n; ++b) {
      terms[b] = bce_term(z(b, 0), y[static_cast<size_t>(b)]);
    }
  });
  loss.resize(1, 1);
  loss(0, 0) = mean_in_order(terms, z.rows());
}

template <class T>
void softmax_cross_entropy_forward(Matrix<T>& loss, const Matrix<T>& z, const std::vector<int32_t>& y) {
  T sum = 0;
  for (Eigen::Index b = 0; b < z.rows(); ++b) {
    const T mx = z.row(b).maxCoeff();
    sum += mx + std::log((z.row(b).array() - mx).exp().sum()) - z(b, y[static_cast<size_t>(b)]);
  }
  loss.resize(1, 1);
  loss(0, 0) = z.rows() > 0 ? sum / static_cast<T>(z.rows()) : T(0);
}

template <class T>
void hadamard_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b) {
  out.resize(a.rows(), a.cols());
  for_element_ranges(a.size(), [&](Eigen::Index k, Eigen::Index n) {
    FlatArray<T>(out.data() + k, n) = ConstFlatArray<T>(a.data() + k, n) * ConstFlatArray<T>(b.data() + k, n);
  });
}

template <class T>
void add_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b) {
  out = a + b;
}

template <class T>
void scale_forward(Matrix<T>& out, const Matrix<T>& in, T s) {
  out = s * in;
}

template <class T>
void listwise_cross_entropy_forward(Matrix<T>& loss, const Matrix<T>& z, const ListwiseTargets& t) {
  T sum = 0, weights = 0;
  for (size_t g = 0; g < t.lists(); ++g) {
    const auto rows = z.col(0).segment(t.begin[g], t.begin[g + 1] - t.begin[g]);
    const T mx = rows.maxCoeff();
    const T log_norm = mx + std::log((rows.array() - mx).exp().sum());
    T ce = 0;
    for (int32_t i = t.begin[g]; i < t.begin[g + 1]; ++i)
      ce += static_cast<T>(t.q[static_cast<size_t>(i)]) * (log_norm - z(i, 0));
    sum += static_cast<T>(t.weight[g]) * ce;
    weights += static_cast<T>(t.weight[g]);
  }
  loss.resize(1, 1);
  loss(0, 0) = weights > 0 ? sum / weights : T(0);
}

#define GNNAV_INSTANTIATE_OPS(T)                                                                                      \
  template void linear_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                                    \
  template void bias_add_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                                  \
  template void attention_scores_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                          \
  template void edge_scores_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const MessageGraph&);          \
  template void leaky_relu_forward<T>(Matrix<T>&, const Matrix<T>&, T);                                               \
  template void edge_softmax_forward<T>(Matrix<T>&, const Matrix<T>&, const MessageGraph&);                           \
  template void aggregate_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const MessageGraph&);            \
  template void head_mean_forward<T>(Matrix<T>&, const Matrix<T>&, int);                                              \
  template void elu_forward<T>(Matrix<T>&, const Matrix<T>&);                                                         \
  template void relu_forward<T>(Matrix<T>&, const Matrix<T>&);                                                        \
  template void dropout_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<uint8_t>&, T);                     \
  template void concat_columns_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                            \
  template void gather_rows_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<int32_t>&);                    \
  template void gather_hadamard_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<std::array<int32_t, 2>>&); \
  template void pair_mlp_tile<T>(PairTile<T>&, const Matrix<T>&, const std::vector<std::array<int32_t, 2>>&,          \
                                 Eigen::Index, Eigen::Index, const PairMlpWeights<T>&);                               \
  template void pair_mlp_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<std::array<int32_t, 2>>&,         \
                                    const PairMlpWeights<T>&, std::vector<PairTile<T>>&);                             \
  template void row_sum_forward<T>(Matrix<T>&, const Matrix<T>&);                                                     \
  template void bce_with_logits_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<float>&);                  \
  template void softmax_cross_entropy_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<int32_t>&);          \
  template void hadamard_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                                  \
  template void add_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                                       \
  template void scale_forward<T>(Matrix<T>&, const Matrix<T>&, T);                                                    \
  template void listwise_cross_entropy_forward<T>(Matrix<T>&, const Matrix<T>&, const ListwiseTargets&);

GNNAV_INSTANTIATE_OPS(float)
GNNAV_INSTANTIATE_OPS(double)

}  // namespace gnnav::models
