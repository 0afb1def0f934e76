#include "gnnav/train/ops_backward.h"

#include "gnnav/models/element_ranges.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/prefetch.h"
#include "gnnav/models/weighted_heads.h"

#include <omp.h>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace gnnav::train {

using models::kParallelRows;

namespace {
template <class T>
void ensure(Matrix<T>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.setZero(rows, cols);
}
template <class T>
Matrix<T>& ensured(Matrix<T>& m, Eigen::Index rows, Eigen::Index cols) {
  ensure(m, rows, cols);
  return m;
}
// d[0, n) += e, or = e (Into::kStore).
template <class T, class Expr>
void put(T* d, Eigen::Index n, const Expr& e, Into into) {
  if (into == Into::kStore)
    models::FlatArray<T>(d, n) = e;
  else
    models::FlatArray<T>(d, n) += e;
}
// d += g (or d = g), elementwise, shared by the threads when large.
template <class T>
void add_into(Matrix<T>& d, const Matrix<T>& g, Into into = Into::kAdd) {
  models::for_element_ranges(g.size(), [&](Eigen::Index b, Eigen::Index n) {
    put(d.data() + b, n, models::ConstFlatArray<T>(g.data() + b, n), into);
  });
}

}  // namespace

PairIndex PairIndex::build(int32_t n, const std::vector<std::array<int32_t, 2>>& pairs) {
  PairIndex p;
  p.begin.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& pr : pairs) {
    ++p.begin[static_cast<size_t>(pr[0]) + 1];
    ++p.begin[static_cast<size_t>(pr[1]) + 1];
  }
  for (int32_t i = 0; i < n; ++i) p.begin[i + 1] += p.begin[i];
  p.entry.resize(pairs.size() * 2);
  std::vector<int32_t> fill(p.begin.begin(), p.begin.end() - 1);
  for (size_t b = 0; b < pairs.size(); ++b) {
    p.entry[fill[pairs[b][0]]++] = static_cast<int32_t>(2 * b);
    p.entry[fill[pairs[b][1]]++] = static_cast<int32_t>(2 * b + 1);
  }
  return p;
}

PairIndex PairIndex::build(int32_t n, const std::vector<int32_t>& rows) {
  PairIndex p;
  p.begin.assign(static_cast<size_t>(n) + 1, 0);
  for (int32_t r : rows) ++p.begin[static_cast<size_t>(r) + 1];
  for (int32_t i = 0; i < n; ++i) p.begin[i + 1] += p.begin[i];
  p.entry.resize(rows.size());
  std::vector<int32_t> fill(p.begin.begin(), p.begin.end() - 1);
  for (size_t b = 0; b < rows.size(); ++b) p.entry[fill[rows[b]]++] = static_cast<int32_t>(2 * b);
  p.row_node = rows;
  return p;
}

template <class T>
void linear_backward(Matrix<T>* d_in, Matrix<T>* d_W, const Matrix<T>& d_out, const Matrix<T>& in, const Matrix<T>& W) {
  if (d_in != nullptr) {
    ensure(*d_in, in.rows(), in.cols());
    d_in->noalias() += d_out * W.transpose();
  }
  if (d_W != nullptr) {
    ensure(*d_W, W.rows(), W.cols());
    if (W.cols() != 1 || in.size() < models::kParallelElements) {
      d_W->noalias() += in.transpose() * d_out;
      return;
    }
    // A vector's weights (the support head's last layer): Eigen's GEMV over the 25,539 rows runs
    // on one thread. Its column-major kernel sums each output down the depth in the same blocks
    // whatever rows it is given, so blocks of 8 outputs (a packet) go to each thread with each
    // output's sum as before.
    const Eigen::Index blocks = (W.rows() + 7) / 8;
    models::for_element_ranges(
        blocks,
        [&](Eigen::Index b, Eigen::Index n) {
          const Eigen::Index first = 8 * b, rows = std::min(W.rows(), 8 * (b + n)) - first;
          d_W->middleRows(first, rows).noalias() += in.middleCols(first, rows).transpose() * d_out;
        },
        2);
  }
}

template <class T>
void bias_add_backward(Matrix<T>* d_in, Matrix<T>* d_b, const Matrix<T>& d_out, Into into_in) {
  if (d_in != nullptr) {
    ensure(*d_in, d_out.rows(), d_out.cols());
    add_into(*d_in, d_out, into_in);
  }
  if (d_b != nullptr) {
    ensure(*d_b, 1, d_out.cols());
    models::for_column_ranges(d_out.cols(), d_out.size(), [&](Eigen::Index c, Eigen::Index m) {
      d_b->row(0).segment(c, m) += d_out.middleCols(c, m).colwise().sum();
    });
  }
}

template <class T>
void attention_scores_backward(Matrix<T>* d_h, Matrix<T>* d_a, const Matrix<T>& d_s, const Matrix<T>& h,
                               const Matrix<T>& a) {
  const Eigen::Index n = h.rows(), heads = a.rows(), f = a.cols();
  if (d_h != nullptr) {
    ensure(*d_h, h.rows(), h.cols());
#pragma omp parallel for schedule(static) if (n > kParallelRows)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index k = 0; k < heads; ++k) d_h->row(i).segment(k * f, f) += d_s(i, k) * a.row(k);
  }
  if (d_a != nullptr) {
    ensure(*d_a, a.rows(), a.cols());
    for (Eigen::Index k = 0; k < heads; ++k) d_a->row(k) += (d_s.col(k).transpose() * h.middleCols(k * f, f));
  }
}

namespace {

// fn(k, dst_k, src_k) for every edge, each thread taking the edges whose source lies in its own
// contiguous range of nodes, all of them in increasing id. A gradient summed into its source's
// row, d[src_k] += ..., then reads the per-edge inputs in order and writes only the thread's
// rows (in cache), and each row still takes its edges in increasing id, the order of the walk
// by source (by_src), so the sums are the same bit for bit.
// The first source of thread t's range out of n: ranges of about equal out-edge counts (a
// hub's edges are many), by the source index's offsets.
inline int32_t source_range_start(const MessageGraph& g, int t, int n) {
  if (t == n) return g.num_nodes;
  if (g.src_begin.size() != static_cast<size_t>(g.num_nodes) + 1)  // no source index: by node count
    return static_cast<int32_t>(int64_t{g.num_nodes} * t / n);
  const int64_t target = int64_t{g.num_edges()} * t / n;
  return static_cast<int32_t>(std::lower_bound(g.src_begin.begin(), g.src_begin.end() - 1, target) -
                              g.src_begin.begin());
}

template <class Fn>
void for_source_edges(const MessageGraph& g, Fn&& fn) {
  const int team = g.num_nodes > kParallelRows ? std::max(1, omp_get_max_threads()) : 1;
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    const int32_t lo = source_range_start(g, t, n), hi = source_range_start(g, t + 1, n);
    for (int32_t i = 0; i < g.num_nodes; ++i)
      for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k) {
        const int32_t j = g.src[k];
        if (j >= lo && j < hi) fn(k, i, j);
      }
  }
}

// o[0, kH) += d[0, kH) through a local copy of d, so the compiler knows the two do not overlap
// and adds them as one vector (kH > 0; elementwise, so the values are the scalar loop's).
template <int kH, class T>
inline void add_row_of(T* o, const T* d) {
  T v[kH];
  for (int h = 0; h < kH; ++h) v[h] = d[h];
  for (int h = 0; h < kH; ++h) o[h] += v[h];
}

// edge_scores_backward with kH heads fixed (0: any, d_e's width), which vectorises the
// first layer's 8: each element still takes its terms in edge order.
template <int kH, class T>
void edge_scores_backward_of(Matrix<T>* d_src, Matrix<T>* d_dst, const Matrix<T>& d_e, const MessageGraph& g) {
  const Eigen::Index heads = kH > 0 ? kH : d_e.cols();
  const T* de = d_e.data();
  auto add_row = [heads](T* o, const T* d) {
    if constexpr (kH > 0)
      add_row_of<kH>(o, d);
    else
      for (Eigen::Index h = 0; h < heads; ++h) o[h] += d[h];
  };
  if (d_dst != nullptr) {
    ensure(*d_dst, g.num_nodes, heads);
#pragma omp parallel for schedule(dynamic, 64) if (g.num_nodes > kParallelRows)
    for (int32_t i = 0; i < g.num_nodes; ++i)
      for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
        add_row(d_dst->data() + Eigen::Index{i} * heads, de + Eigen::Index{k} * heads);
  }
  if (d_src != nullptr) {
    ensure(*d_src, g.num_nodes, heads);
    for_source_edges(g, [&](int32_t k, int32_t, int32_t j) {
      add_row(d_src->data() + Eigen::Index{j} * heads, de + Eigen::Index{k} * heads);
    });
  }
}

}  // namespace

template <class T>
void edge_scores_backward(Matrix<T>* d_src, Matrix<T>* d_dst, const Matrix<T>& d_e, const MessageGraph& g) {
  if (d_e.cols() == 8)  // the first layer's heads as a fixed width: one vector add an edge
    edge_scores_backward_of<8>(d_src, d_dst, d_e, g);
  else
    edge_scores_backward_of<0>(d_src, d_dst, d_e, g);
}

template <class T>
void leaky_relu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, T slope, Into into) {
  ensure(d_in, in.rows(), in.cols());
  // On the threads (the first layer's 605,000 x 8 scores on the benchmark graph) in ranges that
  // meet the whole array's packets and tail, so the values are one thread's bit for bit.
  using A = models::ConstFlatArray<T>;
  models::for_packet_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    put(d_in.data() + b, n,
        A(d_out.data() + b, n) *
            (A(in.data() + b, n) > T(0)).select(Eigen::Array<T, Eigen::Dynamic, 1>::Ones(n), slope),
        into);
  });
}

namespace {

// One destination's edges [b, end) of edge_softmax_backward, H heads, stored (Into::kStore).
// With H fixed the loops over heads run as one vector operation per edge; each head's dot keeps
// its order over the edges, and each element is 0 + x as the zero-filled buffer gave, which is
// x rounded once whether or not the compiler fuses the multiply and the add: the values are the
// loop by head's. (Added to a nonzero buffer, a fused and an unfused multiply-add differ, and
// the vectorised loop need not fuse where the scalar one does: that case runs by head.)
template <int H, class T>
void softmax_backward_edges_stored(T* d_e, const T* alpha, const T* d_alpha, int32_t b, int32_t end) {
  T dot[H] = {};
  for (int32_t k = b; k < end; ++k)
    for (int h = 0; h < H; ++h) dot[h] += alpha[k * H + h] * d_alpha[k * H + h];
  for (int32_t k = b; k < end; ++k)
    for (int h = 0; h < H; ++h) {
      const Eigen::Index i = Eigen::Index{k} * H + h;
      d_e[i] = T(0) + alpha[i] * (d_alpha[i] - dot[h]);
    }
}

// The same for any head count, head by head.
template <class T>
void softmax_backward_edges_by_head(Matrix<T>& d_e, const Matrix<T>& alpha, const Matrix<T>& d_alpha, int32_t b,
                                    int32_t end, Into into) {
  for (Eigen::Index h = 0; h < alpha.cols(); ++h) {
    T dot = 0;
    for (int32_t k = b; k < end; ++k) dot += alpha(k, h) * d_alpha(k, h);
    if (into == Into::kStore)
      for (int32_t k = b; k < end; ++k) d_e(k, h) = T(0) + alpha(k, h) * (d_alpha(k, h) - dot);
    else
      for (int32_t k = b; k < end; ++k) d_e(k, h) += alpha(k, h) * (d_alpha(k, h) - dot);
  }
}

}  // namespace

template <class T>
void edge_softmax_backward(Matrix<T>& d_e, const Matrix<T>& d_alpha, const Matrix<T>& alpha, const MessageGraph& g,
                           Into into) {
  const Eigen::Index heads = alpha.cols();
  ensure(d_e, alpha.rows(), heads);
#pragma omp parallel for schedule(dynamic, 64) if (g.num_nodes > kParallelRows)
  for (int32_t i = 0; i < g.num_nodes; ++i) {
    const int32_t b = g.dst_begin[i], end = g.dst_begin[i + 1];
    if (heads == 8 && into == Into::kStore)
      softmax_backward_edges_stored<8>(d_e.data(), alpha.data(), d_alpha.data(), b, end);
    else
      softmax_backward_edges_by_head(d_e, alpha, d_alpha, b, end, into);
  }
}

namespace {

#if defined(__AVX2__)
// The dots of one edge's 8 heads of 8 features, out[h] = sum_c u[8h + c] v[8h + c], each summed
// as Eigen's fixed-size dot of 8 floats sums it (predux of one packet's products):
// ((p0 + p4) + (p2 + p6)) + ((p1 + p5) + (p3 + p7)). Here each step of that tree is one vector
// add over the heads' products moved side by side, instead of a horizontal reduction a head
// (the same adds of the same values, so the same sums bit for bit). Returns heads in order.
inline __m256 head_dots_8x8(const float* u, const float* v) {
  __m256 p[8], q[4], r[2];
  for (int h = 0; h < 8; ++h) p[h] = _mm256_mul_ps(_mm256_loadu_ps(u + 8 * h), _mm256_loadu_ps(v + 8 * h));
  // q[j]: lanes c < 4 of heads 2j (low half) and 2j + 1 (high half), p[c] + p[c + 4].
  for (int j = 0; j < 4; ++j)
    q[j] = _mm256_add_ps(_mm256_permute2f128_ps(p[2 * j], p[2 * j + 1], 0x20),
                         _mm256_permute2f128_ps(p[2 * j], p[2 * j + 1], 0x31));
  // r[k]: (q0 + q2, q1 + q3) of heads 4k, 4k + 2 (low half) and 4k + 1, 4k + 3 (high half).
  for (int k = 0; k < 2; ++k)
    r[k] = _mm256_add_ps(_mm256_shuffle_ps(q[2 * k], q[2 * k + 1], _MM_SHUFFLE(1, 0, 1, 0)),
                         _mm256_shuffle_ps(q[2 * k], q[2 * k + 1], _MM_SHUFFLE(3, 2, 3, 2)));
  // The last step gives heads 0, 2, 4, 6 | 1, 3, 5, 7.
  const __m256 s = _mm256_add_ps(_mm256_shuffle_ps(r[0], r[1], _MM_SHUFFLE(2, 0, 2, 0)),
                                 _mm256_shuffle_ps(r[0], r[1], _MM_SHUFFLE(3, 1, 3, 1)));
  return _mm256_permutevar8x32_ps(s, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
}

// aggregate_backward's d_alpha for the first layer's shape: d_alpha[k, h] (+)= the dot of
// d_out's row dst_k and x's row src_k in head h. Stored as 0 + dot, as the general loop does.
inline void edge_head_dots_8x8(float* d_alpha, const float* d_out, const float* x, const MessageGraph& g, Into into) {
#pragma omp parallel for schedule(dynamic, 64) if (g.num_nodes > kParallelRows)
  for (int32_t i = 0; i < g.num_nodes; ++i)
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k) {
      float* o = d_alpha + Eigen::Index{k} * 8;
      const __m256 base = into == Into::kStore ? _mm256_setzero_ps() : _mm256_loadu_ps(o);
      _mm256_storeu_ps(
          o, _mm256_add_ps(base, head_dots_8x8(d_out + Eigen::Index{i} * 64, x + Eigen::Index{g.src[k]} * 64)));
    }
}
#endif

// d_x[j] += sum over the edges k out of j of alpha[k, h] d_out[dst_k, head h] (for_source_edges).
// Walking by_src instead read alpha's rows in a random order (19 MB at 8 heads on the benchmark
// graph), a cache miss an edge.
template <class T>
void aggregate_source_backward(Matrix<T>& d_x, const Matrix<T>& d_out, const Matrix<T>& alpha, const MessageGraph& g) {
  const Eigen::Index heads = alpha.cols(), cols = d_x.cols(), f = cols / heads;
  for_source_edges(g, [&](int32_t k, int32_t i, int32_t j) {
    models::add_weighted_heads(d_x.data() + Eigen::Index{j} * cols, d_out.data() + Eigen::Index{i} * cols,
                               alpha.data() + Eigen::Index{k} * heads, heads, f);
  });
}

// aggregate_backward's d_alpha: d_alpha[k, h] (+)= the dot of d_out's row dst_k and x's row
// src_k in head h, stored as 0 + dot (Into::kStore).
template <class T>
void edge_head_dots(Matrix<T>& d_alpha, const Matrix<T>& d_out, const Matrix<T>& x, const MessageGraph& g, Into into) {
  const Eigen::Index heads = d_alpha.cols(), f = x.cols() / heads;
#if defined(__AVX2__)
  if constexpr (std::is_same_v<T, float>) {
    if (heads == 8 && f == 8) {
      edge_head_dots_8x8(d_alpha.data(), d_out.data(), x.data(), g, into);
      return;
    }
  }
#endif
  // The first layer's shape (8 features a head) in fixed-size dots: one packet's product and
  // reduction each, what Eigen's dynamic segment dot computes there, without its dispatch.
  using Fixed = Eigen::Map<const Eigen::Matrix<T, 1, 8>>;
#pragma omp parallel for schedule(dynamic, 64) if (g.num_nodes > kParallelRows)
  for (int32_t i = 0; i < g.num_nodes; ++i)
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
      for (Eigen::Index h = 0; h < heads; ++h) {
        const T dot = f == 8 ? Fixed(d_out.data() + Eigen::Index{i} * x.cols() + h * 8)
                                   .dot(Fixed(x.data() + Eigen::Index{g.src[k]} * x.cols() + h * 8))
                             : d_out.row(i).segment(h * f, f).dot(x.row(g.src[k]).segment(h * f, f));
        d_alpha(k, h) = (into == Into::kStore ? T(0) : d_alpha(k, h)) + dot;
      }
}

}  // namespace

template <class T>
void aggregate_backward(Matrix<T>* d_alpha, Matrix<T>* d_x, const Matrix<T>& d_out, const Matrix<T>& alpha,
                        const Matrix<T>& x, const MessageGraph& g, Into into_alpha) {
  if (d_alpha != nullptr) edge_head_dots(ensured(*d_alpha, alpha.rows(), alpha.cols()), d_out, x, g, into_alpha);
  if (d_x != nullptr) aggregate_source_backward(ensured(*d_x, x.rows(), x.cols()), d_out, alpha, g);
}

template <class T>
void head_mean_backward(Matrix<T>& d_in, const Matrix<T>& d_out, int heads) {
  const Eigen::Index f = d_out.cols();
  ensure(d_in, d_out.rows(), f * heads);
  const T s = T(1) / static_cast<T>(heads);
  for (int h = 0; h < heads; ++h) d_in.middleCols(h * f, f) += s * d_out;
}

template <class T>
void elu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, const Matrix<T>& out) {
  ensure(d_in, in.rows(), in.cols());
  using A = models::ConstFlatArray<T>;  // on the threads, as leaky_relu_backward
  models::for_packet_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    models::FlatArray<T>(d_in.data() + b, n) +=
        A(d_out.data() + b, n) *
        (A(in.data() + b, n) > T(0)).select(Eigen::Array<T, Eigen::Dynamic, 1>::Ones(n), A(out.data() + b, n) + T(1));
  });
}

template <class T>
void relu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, Into into) {
  ensure(d_in, in.rows(), in.cols());
  models::for_element_ranges(in.size(), [&](Eigen::Index b, Eigen::Index n) {
    put(d_in.data() + b, n,
        (models::ConstFlatArray<T>(in.data() + b, n) > T(0))
            .select(models::ConstFlatArray<T>(d_out.data() + b, n), T(0)),
        into);
  });
}

template <class T>
void dropout_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const std::vector<uint8_t>& kept, T keep, Into into) {
  ensure(d_in, d_out.rows(), d_out.cols());
  // Plain loops, which the compiler vectorises: Eigen has no packet cast from bytes to floats,
  // and its expression ran one element at a time.
  T* d = d_in.data();
  const T* g = d_out.data();
  const uint8_t* m = kept.data();
  models::for_element_ranges(d_out.size(), [&](Eigen::Index b, Eigen::Index n) {
    if (into == Into::kStore) {
      for (Eigen::Index i = b; i < b + n; ++i) d[i] = g[i] * (keep * static_cast<T>(m[i]));
    } else {
      for (Eigen::Index i = b; i < b + n; ++i) d[i] += g[i] * (keep * static_cast<T>(m[i]));
    }
  });
}

template <class T>
void concat_columns_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out) {
  // Both gradients arrive sized like their inputs (the tape allocates them).
  if (d_a != nullptr) *d_a += d_out.leftCols(d_a->cols());
  if (d_b != nullptr) *d_b += d_out.rightCols(d_b->cols());
}

template <class T>
void gather_rows_backward(Matrix<T>& d_x, const Matrix<T>& d_out, const PairIndex& index) {
  const int32_t n = static_cast<int32_t>(index.begin.size()) - 1;
  ensure(d_x, n, d_out.cols());
  if (n > kParallelRows) {
#pragma omp parallel for schedule(dynamic, 64)
    for (int32_t j = 0; j < n; ++j)
      for (int32_t t = index.begin[j]; t < index.begin[j + 1]; ++t) d_x.row(j) += d_out.row(index.entry[t] / 2);
    return;
  }
  // Few rows (the support head's 25,539 gathers of a few hundred categories): split by columns.
  const auto work = static_cast<Eigen::Index>(index.entry.size()) * d_out.cols();
  models::for_column_ranges(d_out.cols(), work, [&](Eigen::Index c, Eigen::Index m) {
    if (!index.row_node.empty()) {
      // In row order: each node's rows are added in the index's order (increasing) all the
      // same, and d_out streams from memory instead of being read in the nodes' order.
      for (size_t b = 0; b < index.row_node.size(); ++b)
        d_x.row(index.row_node[b]).segment(c, m) += d_out.row(static_cast<Eigen::Index>(b)).segment(c, m);
      return;
    }
    for (int32_t j = 0; j < n; ++j)
      for (int32_t t = index.begin[j]; t < index.begin[j + 1]; ++t)
        d_x.row(j).segment(c, m) += d_out.row(index.entry[t] / 2).segment(c, m);
  });
}

template <class T>
void gather_hadamard_backward(Matrix<T>& d_x, const Matrix<T>& d_out, const Matrix<T>& x,
                              const std::vector<std::array<int32_t, 2>>& pairs, const PairIndex& index) {
  ensure(d_x, x.rows(), x.cols());
  const auto rows = static_cast<int32_t>(x.rows());
  if (rows > kParallelRows) {
#pragma omp parallel for schedule(dynamic, 16)
    for (int32_t j = 0; j < rows; ++j)
      for (int32_t t = index.begin[j]; t < index.begin[j + 1]; ++t) {
        const int32_t b = index.entry[t] / 2, side = index.entry[t] % 2;
        d_x.row(j) += d_out.row(b).cwiseProduct(x.row(pairs[b][1 - side]));
      }
    return;
  }
  const auto work = static_cast<Eigen::Index>(index.entry.size()) * x.cols();  // as gather_rows_backward
  models::for_column_ranges(x.cols(), work, [&](Eigen::Index c, Eigen::Index m) {
    for (int32_t j = 0; j < rows; ++j)
      for (int32_t t = index.begin[j]; t < index.begin[j + 1]; ++t) {
        const int32_t b = index.entry[t] / 2, side = index.entry[t] % 2;
        d_x.row(j).segment(c, m) += d_out.row(b).segment(c, m).cwiseProduct(x.row(pairs[b][1 - side]).segment(c, m));
      }
  });
}

template <class T>
void pair_mlp_tile_gradients(PairTileGrads<T>& s, const Matrix<T>& d_out, const Matrix<T>& x,
                             const std::vector<std::array<int32_t, 2>>& pairs, Eigen::Index first, Eigen::Index n,
                             const models::PairMlpWeights<T>& w) {
  const Matrix<T>& z = s.tile.z;
  const Matrix<T>& hidden = s.tile.pre;  // ReLU(pre): positive exactly where pre is
  const auto g = d_out.middleRows(first, n);
  s.d_b2 += g.sum();
  s.d_pre.noalias() = g * w.w2.transpose();
  s.d_pre.array() = (hidden.array() > T(0)).select(s.d_pre.array(), T(0));
  s.d_w2.noalias() += hidden.transpose() * g;
  s.d_b1 += s.d_pre.colwise().sum();
  s.d_w1.noalias() += z.transpose() * s.d_pre;
  s.d_z.noalias() = s.d_pre * w.w1.transpose();
  const Eigen::Index f = x.cols();
  for (Eigen::Index b = 0; b < n; ++b) {
    if (b + models::kPrefetchAhead < n) {  // prefetch.h: the rows are scattered over 1.3 MB tables
      const auto& [pu, pv] = pairs[static_cast<size_t>(first + b + models::kPrefetchAhead)];
      models::prefetch_row<true>(s.d_x.data() + Eigen::Index{pu} * f, f);
      models::prefetch_row<true>(s.d_x.data() + Eigen::Index{pv} * f, f);
      models::prefetch_row(x.data() + Eigen::Index{pu} * f, f);
      models::prefetch_row(x.data() + Eigen::Index{pv} * f, f);
    }
    const auto& [u, v] = pairs[static_cast<size_t>(first + b)];
    const models::ConstFlatArray<T> dz(s.d_z.data() + b * f, f), xu(x.data() + Eigen::Index{u} * f, f),
        xv(x.data() + Eigen::Index{v} * f, f);
    models::FlatArray<T>(s.d_x.data() + Eigen::Index{u} * f, f) += dz * xv;
    models::FlatArray<T>(s.d_x.data() + Eigen::Index{v} * f, f) += dz * xu;
  }
}

template <class T>
void zero_pair_mlp_sums(std::vector<PairTileGrads<T>>& threads, const Matrix<T>& x,
                        const models::PairMlpWeights<T>& w) {
  threads.resize(std::max<size_t>(threads.size(), static_cast<size_t>(std::max(1, omp_get_max_threads()))));
  for (auto& s : threads) {
    s.d_x.setZero(x.rows(), x.cols());
    s.d_w1.setZero(w.w1.rows(), w.w1.cols());
    s.d_b1.setZero(1, w.b1.cols());
    s.d_w2.setZero(w.w2.rows(), 1);
    s.d_b2 = T(0);
  }
}

namespace {

// target += the first `threads` threads' sums of member m, in thread order.
template <class T, class Member>
void add_thread_sums(Matrix<T>& target, const std::vector<PairTileGrads<T>>& threads, int count, Member m) {
  models::for_element_ranges(target.size(), [&](Eigen::Index b, Eigen::Index n) {
    for (int t = 0; t < count; ++t)
      models::FlatArray<T>(target.data() + b, n) +=
          models::ConstFlatArray<T>((threads[static_cast<size_t>(t)].*m).data() + b, n);
  });
}

}  // namespace

template <class T>
void add_pair_mlp_sums(const PairMlpGrads<T>& d, const std::vector<PairTileGrads<T>>& threads, int count,
                       const Matrix<T>& x, const models::PairMlpWeights<T>& w) {
  using G = PairTileGrads<T>;
  if (d.x != nullptr) add_thread_sums(ensured(*d.x, x.rows(), x.cols()), threads, count, &G::d_x);
  if (d.w1 != nullptr) add_thread_sums(ensured(*d.w1, w.w1.rows(), w.w1.cols()), threads, count, &G::d_w1);
  if (d.b1 != nullptr) add_thread_sums(ensured(*d.b1, 1, w.b1.cols()), threads, count, &G::d_b1);
  if (d.w2 != nullptr) add_thread_sums(ensured(*d.w2, w.w2.rows(), 1), threads, count, &G::d_w2);
  if (d.b2 != nullptr) {
    ensure(*d.b2, 1, 1);
    for (int t = 0; t < count; ++t) (*d.b2)(0, 0) += threads[static_cast<size_t>(t)].d_b2;
  }
}

template <class T>
void pair_mlp_backward(const PairMlpGrads<T>& d, const Matrix<T>& d_out, const Matrix<T>& x,
                       const std::vector<std::array<int32_t, 2>>& pairs, const models::PairMlpWeights<T>& w,
                       std::vector<PairTileGrads<T>>& threads) {
  zero_pair_mlp_sums(threads, x, w);
  const int count = models::for_row_tiles(d_out.rows(), models::kPairTile, threads,
                                          [&](Eigen::Index first, Eigen::Index n, PairTileGrads<T>& s) {
                                            models::pair_mlp_tile(s.tile, x, pairs, first, n, w);
                                            s.tile.pre = s.tile.pre.cwiseMax(T(0));
                                            pair_mlp_tile_gradients(s, d_out, x, pairs, first, n, w);
                                          });
  add_pair_mlp_sums(d, threads, count, x, w);
}

template <class T>
void row_sum_backward(Matrix<T>& d_in, const Matrix<T>& d_out) {
  d_in.colwise() += d_out.col(0);
}

template <class T>
void bce_with_logits_backward(Matrix<T>& d_z, const Matrix<T>& z, const std::vector<float>& y, T d_loss) {
  ensure(d_z, z.rows(), 1);
  const T scale = d_loss / static_cast<T>(std::max<Eigen::Index>(z.rows(), 1));
  // Each element on its own (an exp each), so split across the threads with the same values.
  models::for_element_ranges(z.rows(), [&](Eigen::Index first, Eigen::Index n) {
    for (Eigen::Index b = first; b < first + n; ++b) {
      d_z(b, 0) += bce_logit_gradient(z(b, 0), y[static_cast<size_t>(b)], scale);
    }
  });
}

template <class T>
void softmax_cross_entropy_backward(Matrix<T>& d_z, const Matrix<T>& z, const std::vector<int32_t>& y, T d_loss) {
  ensure(d_z, z.rows(), z.cols());
  const T scale = d_loss / static_cast<T>(std::max<Eigen::Index>(z.rows(), 1));
  for (Eigen::Index b = 0; b < z.rows(); ++b) {
    const T mx = z.row(b).maxCoeff();
    const auto e = (z.row(b).array() - mx).exp();
    const T inv = T(1) / e.sum();
    for (Eigen::Index c = 0; c < z.cols(); ++c)
      d_z(b, c) += scale * (e(c) * inv - (c == y[static_cast<size_t>(b)] ? T(1) : T(0)));
  }
}

template <class T>
void hadamard_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out, const Matrix<T>& a, const Matrix<T>& b,
                       Into into_a, Into into_b) {
  const auto add_product = [&](Matrix<T>& d, const Matrix<T>& other, Into into) {
    models::for_element_ranges(d_out.size(), [&](Eigen::Index k, Eigen::Index n) {
      put(d.data() + k, n,
          models::ConstFlatArray<T>(d_out.data() + k, n) * models::ConstFlatArray<T>(other.data() + k, n), into);
    });
  };
  if (d_a) add_product(*d_a, b, into_a);
  if (d_b) add_product(*d_b, a, into_b);
}

template <class T>
void add_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out) {
  if (d_a) add_into(*d_a, d_out);
  if (d_b) add_into(*d_b, d_out);
}

template <class T>
void listwise_cross_entropy_backward(Matrix<T>& d_z, const Matrix<T>& z, const models::ListwiseTargets& t, T d_loss) {
  ensure(d_z, z.rows(), 1);
  T weights = 0;
  for (float w : t.weight) weights += static_cast<T>(w);
  if (weights <= 0) return;
  for (size_t g = 0; g < t.lists(); ++g) {
    const int32_t b = t.begin[g], e = t.begin[g + 1];
    const auto rows = z.col(0).segment(b, e - b);
    const T mx = rows.maxCoeff();
    const T inv = T(1) / (rows.array() - mx).exp().sum();
    T mass = 0;
    for (int32_t i = b; i < e; ++i) mass += static_cast<T>(t.q[static_cast<size_t>(i)]);
    const T scale = d_loss * static_cast<T>(t.weight[g]) / weights;
    for (int32_t i = b; i < e; ++i)
      d_z(i, 0) += scale * (std::exp(z(i, 0) - mx) * inv * mass - static_cast<T>(t.q[static_cast<size_t>(i)]));
  }
}

#define GNNAV_INSTANTIATE_BACKWARD(T)                                                                                \
  template void linear_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, const Matrix<T>&, const Matrix<T>&);    \
  template void bias_add_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, Into);                                \
  template void attention_scores_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, const Matrix<T>&,             \
                                             const Matrix<T>&);                                                      \
  template void edge_scores_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, const MessageGraph&);              \
  template void leaky_relu_backward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, T, Into);                     \
  template void edge_softmax_backward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const MessageGraph&, Into); \
  template void aggregate_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, const Matrix<T>&, const Matrix<T>&,  \
                                      const MessageGraph&, Into);                                                    \
  template void head_mean_backward<T>(Matrix<T>&, const Matrix<T>&, int);                                            \
  template void elu_backward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                   \
  template void relu_backward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, Into);                              \
  template void dropout_backward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<uint8_t>&, T, Into);             \
  template void concat_columns_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&);                                \
  template void gather_rows_backward<T>(Matrix<T>&, const Matrix<T>&, const PairIndex&);                             \
  template void gather_hadamard_backward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&,                          \
                                            const std::vector<std::array<int32_t, 2>>&, const PairIndex&);           \
  template void pair_mlp_backward<T>(const PairMlpGrads<T>&, const Matrix<T>&, const Matrix<T>&,                     \
                                     const std::vector<std::array<int32_t, 2>>&, const models::PairMlpWeights<T>&,   \
                                     std::vector<PairTileGrads<T>>&);                                                \
  template void pair_mlp_tile_gradients<T>(PairTileGrads<T>&, const Matrix<T>&, const Matrix<T>&,                    \
                                           const std::vector<std::array<int32_t, 2>>&, Eigen::Index, Eigen::Index,   \
                                           const models::PairMlpWeights<T>&);                                        \
  template void zero_pair_mlp_sums<T>(std::vector<PairTileGrads<T>>&, const Matrix<T>&,                              \
                                      const models::PairMlpWeights<T>&);                                             \
  template void add_pair_mlp_sums<T>(const PairMlpGrads<T>&, const std::vector<PairTileGrads<T>>&, int,              \
                                     const Matrix<T>&, const models::PairMlpWeights<T>&);                            \
  template void row_sum_backward<T>(Matrix<T>&, const Matrix<T>&);                                                   \
  template void bce_with_logits_backward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<float>&, T);             \
  template void softmax_cross_entropy_backward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<int32_t>&, T);     \
  template void hadamard_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&, const Matrix<T>&, const Matrix<T>&,   \
                                     Into, Into);                                                                    \
  template void add_backward<T>(Matrix<T>*, Matrix<T>*, const Matrix<T>&);                                           \
  template void listwise_cross_entropy_backward<T>(Matrix<T>&, const Matrix<T>&, const models::ListwiseTargets&, T);

GNNAV_INSTANTIATE_BACKWARD(float)
GNNAV_INSTANTIATE_BACKWARD(double)

}  // namespace gnnav::train
