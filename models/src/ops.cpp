#include "gnnav/models/ops.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gnnav::models {

template <class T>
void linear_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& W) {
  out.noalias() = in * W;
}

template <class T>
void bias_add_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& b) {
  out = in;
  out.rowwise() += b.row(0);
}

template <class T>
void attention_scores_forward(Matrix<T>& s, const Matrix<T>& h, const Matrix<T>& a) {
  const Eigen::Index n = h.rows(), heads = a.rows(), f = a.cols();
  s.resize(n, heads);
#pragma omp parallel for schedule(static) if(n > kParallelRows)
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < heads; ++k) s(i, k) = h.row(i).segment(k * f, f).dot(a.row(k));
}

template <class T>
void edge_scores_forward(Matrix<T>& e, const Matrix<T>& s_src, const Matrix<T>& s_dst, const MessageGraph& g) {
  const Eigen::Index m = g.num_edges();
  e.resize(m, s_src.cols());
#pragma omp parallel for schedule(static) if(m > kParallelRows)
  for (Eigen::Index k = 0; k < m; ++k) e.row(k) = s_src.row(g.src[k]) + s_dst.row(g.dst[k]);
}

template <class T>
void leaky_relu_forward(Matrix<T>& out, const Matrix<T>& in, T slope) {
  out = in.unaryExpr([slope](T x) { return x > T(0) ? x : slope * x; });
}

template <class T>
void edge_softmax_forward(Matrix<T>& alpha, const Matrix<T>& e, const MessageGraph& g) {
  const Eigen::Index heads = e.cols();
  alpha.resize(e.rows(), heads);
#pragma omp parallel for schedule(dynamic, 64) if(g.num_nodes > kParallelRows)
  for (int32_t i = 0; i < g.num_nodes; ++i) {
    const int32_t b = g.dst_begin[i], end = g.dst_begin[i + 1];
    if (b == end) continue;
    for (Eigen::Index h = 0; h < heads; ++h) {
      T mx = -std::numeric_limits<T>::infinity();
      for (int32_t k = b; k < end; ++k) mx = std::max(mx, e(k, h));
      T sum = 0;
      for (int32_t k = b; k < end; ++k) sum += (alpha(k, h) = std::exp(e(k, h) - mx));
      const T inv = T(1) / sum;
      for (int32_t k = b; k < end; ++k) alpha(k, h) *= inv;
    }
  }
}

template <class T>
void aggregate_forward(Matrix<T>& out, const Matrix<T>& alpha, const Matrix<T>& x, const MessageGraph& g) {
  const Eigen::Index heads = alpha.cols(), f = x.cols() / heads;
  out.setZero(g.num_nodes, x.cols());
#pragma omp parallel for schedule(dynamic, 64) if(g.num_nodes > kParallelRows)
  for (int32_t i = 0; i < g.num_nodes; ++i)
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
      for (Eigen::Index h = 0; h < heads; ++h)
        out.row(i).segment(h * f, f) += alpha(k, h) * x.row(g.src[k]).segment(h * f, f);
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
  out = in.unaryExpr([](T x) { return x > T(0) ? x : std::expm1(x); });
}

template <class T>
void relu_forward(Matrix<T>& out, const Matrix<T>& in) {
  out = in.cwiseMax(T(0));
}

template <class T>
void dropout_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& mask) {
  out = in.cwiseProduct(mask);
}

template <class T>
void concat_columns_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b) {
  out.resize(a.rows(), a.cols() + b.cols());
  out << a, b;
}

template <class T>
void gather_rows_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<int32_t>& idx) {
  out.resize(static_cast<Eigen::Index>(idx.size()), x.cols());
#pragma omp parallel for schedule(static) if(static_cast<Eigen::Index>(idx.size()) > kParallelRows)
  for (Eigen::Index b = 0; b < static_cast<Eigen::Index>(idx.size()); ++b) out.row(b) = x.row(idx[b]);
}

template <class T>
void gather_hadamard_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs) {
  out.resize(static_cast<Eigen::Index>(pairs.size()), x.cols());
#pragma omp parallel for schedule(static) if(static_cast<Eigen::Index>(pairs.size()) > kParallelRows)
  for (Eigen::Index b = 0; b < static_cast<Eigen::Index>(pairs.size()); ++b)
    out.row(b) = x.row(pairs[b][0]).cwiseProduct(x.row(pairs[b][1]));
}

template <class T>
void row_sum_forward(Matrix<T>& out, const Matrix<T>& in) {
  out = in.rowwise().sum();
}

template <class T>
void bce_with_logits_forward(Matrix<T>& loss, const Matrix<T>& z, const std::vector<float>& y) {
  T sum = 0;
  for (Eigen::Index b = 0; b < z.rows(); ++b) {
    const T v = z(b, 0);
    sum += std::max(v, T(0)) - v * static_cast<T>(y[b]) + std::log1p(std::exp(-std::abs(v)));
  }
  loss.resize(1, 1);
  loss(0, 0) = z.rows() > 0 ? sum / static_cast<T>(z.rows()) : T(0);
}

#define GNNAV_INSTANTIATE_OPS(T)                                                                              \
  template void linear_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                           \
  template void bias_add_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                         \
  template void attention_scores_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                 \
  template void edge_scores_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const MessageGraph&); \
  template void leaky_relu_forward<T>(Matrix<T>&, const Matrix<T>&, T);                                      \
  template void edge_softmax_forward<T>(Matrix<T>&, const Matrix<T>&, const MessageGraph&);                  \
  template void aggregate_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&, const MessageGraph&);   \
  template void head_mean_forward<T>(Matrix<T>&, const Matrix<T>&, int);                                     \
  template void elu_forward<T>(Matrix<T>&, const Matrix<T>&);                                                \
  template void relu_forward<T>(Matrix<T>&, const Matrix<T>&);                                               \
  template void dropout_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                          \
  template void concat_columns_forward<T>(Matrix<T>&, const Matrix<T>&, const Matrix<T>&);                   \
  template void gather_rows_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<int32_t>&);           \
  template void gather_hadamard_forward<T>(Matrix<T>&, const Matrix<T>&,                                     \
                                           const std::vector<std::array<int32_t, 2>>&);                      \
  template void row_sum_forward<T>(Matrix<T>&, const Matrix<T>&);                                            \
  template void bce_with_logits_forward<T>(Matrix<T>&, const Matrix<T>&, const std::vector<float>&);

GNNAV_INSTANTIATE_OPS(float)
GNNAV_INSTANTIATE_OPS(double)

}  // namespace gnnav::models
