#pragma once
// The forward half of every operation of the model, as plain functions (llm.c style):
// op_forward(out, inputs..., params...). Shapes are in the comment above each; N nodes, E
// message edges (self loops included), H heads, F features per head, B node pairs. `out` is
// resized by the function. The backward halves live in train/ (the robot never needs them).
//
// A GATConv layer (PyTorch Geometric; Velickovic et al.) is, per head h:
//   x'_i = sum_{j in N(i) + {i}} alpha_ij W x_j,
//   alpha_ij = softmax_j( LeakyReLU( a_src . W x_j + a_dst . W x_i ) )
// and is composed here as linear -> attention_scores (src and dst) -> edge_scores (the
// SDDMM-style per-edge sum) -> leaky_relu -> edge_softmax -> [dropout] -> aggregate (SpMM)
// -> [head_mean] -> bias. Parallel over rows with OpenMP; each output element is computed by
// one thread in a fixed order, so results do not depend on scheduling.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gnnav/models/message_graph.h"
#include "gnnav/models/tensor.h"

namespace gnnav::models {

// Loops over fewer rows than this run on one thread: OpenMP's fork, join and spin-wait cost
// more than they save on small inputs (the robot's scene graphs have ~100 nodes).
inline constexpr long kParallelRows = 2048;

// out[N, O] = in[N, I] * W[I, O]
template <class T>
void linear_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& W);

// out[N, O] = in[N, O] + b[1, O] (broadcast over rows)
template <class T>
void bias_add_forward(Matrix<T>& out, const Matrix<T>& in, const Matrix<T>& b);

// s[N, H]: s[n, h] = sum_f h[n, h*F + f] * a[h, f]     (h: [N, H*F], a: [H, F])
template <class T>
void attention_scores_forward(Matrix<T>& s, const Matrix<T>& h, const Matrix<T>& a);

// e[E, H]: e[k, h] = s_src[src[k], h] + s_dst[dst[k], h]
template <class T>
void edge_scores_forward(Matrix<T>& e, const Matrix<T>& s_src, const Matrix<T>& s_dst, const MessageGraph& g);

// out = in where in > 0, slope * in elsewhere (any shape)
template <class T>
void leaky_relu_forward(Matrix<T>& out, const Matrix<T>& in, T slope);

// alpha[E, H]: softmax of e over the incoming edges of each destination, per head, after
// subtracting the row maximum (so exp never overflows).
template <class T>
void edge_softmax_forward(Matrix<T>& alpha, const Matrix<T>& e, const MessageGraph& g);

// out[N, H*F]: out[i, h*F + f] = sum_{k in in(i)} alpha[k, h] * x[src[k], h*F + f]
template <class T>
void aggregate_forward(Matrix<T>& out, const Matrix<T>& alpha, const Matrix<T>& x, const MessageGraph& g);

// out[N, F] = mean over heads of in[N, H*F]
template <class T>
void head_mean_forward(Matrix<T>& out, const Matrix<T>& in, int heads);

// ELU (alpha 1), ReLU: elementwise, any shape
template <class T>
void elu_forward(Matrix<T>& out, const Matrix<T>& in);
template <class T>
void relu_forward(Matrix<T>& out, const Matrix<T>& in);

// out = in * keep where kept[i] is 1, 0 where it is 0 (keep = 1/(1-p)), any shape. The mask is
// one byte an element: a float mask of the support head's 1.6 M elements cost its writes.
template <class T>
void dropout_forward(Matrix<T>& out, const Matrix<T>& in, const std::vector<uint8_t>& kept, T keep);

// out[N, A+B] = [a[N, A], b[N, B]]
template <class T>
void concat_columns_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b);

// out[B, F] = x[idx[b], :]
template <class T>
void gather_rows_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<int32_t>& idx);

// out[B, F] = x[pairs[b][0], :] (*) x[pairs[b][1], :]   (the Hadamard product of gathered rows)
template <class T>
void gather_hadamard_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs);

// The MLP link predictor on gathered pairs as one operation (W1: [F, K], b1: [1, K], W2: [K, 1],
// b2: [1, 1]):
//   out[B, 1] = ReLU( (x[pairs[b][0], :] (*) x[pairs[b][1], :]) W1 + b1 ) W2 + b2
// that is gather_hadamard -> linear -> bias_add -> relu -> linear -> bias_add, computed
// kPairTile pairs at a time on each thread so that a tile's activations stay in the core's
// cache. Composed, each activation is a [B, K] matrix that goes out to memory and back (130 MB
// at B = 510,000, K = 64), and that traffic cost more than the products. score_pairs uses it
// from kTiledPairs pairs on: below, the composed ops' matrices fit the cache anyway, and the
// small graphs (VG150, THOR101) train the weights they always did.
inline constexpr Eigen::Index kPairTile = 1024;
inline constexpr size_t kTiledPairs = 16384;

template <class T>
struct PairMlpWeights {
  const Matrix<T>& w1;
  const Matrix<T>& b1;
  const Matrix<T>& w2;
  const Matrix<T>& b2;
};

// One thread's tile activations, kept between calls so that an epoch allocates nothing.
template <class T>
struct PairTile {
  Matrix<T> z, pre;  // [n, F] the gathered products; [n, K] z W1 + b1
};

// tile.z and tile.pre of the pairs [first, first + n)
template <class T>
void pair_mlp_tile(PairTile<T>& tile, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                   Eigen::Index first, Eigen::Index n, const PairMlpWeights<T>& w);

// out[B, 1] as above; `tiles` holds one PairTile a thread.
template <class T>
void pair_mlp_forward(Matrix<T>& out, const Matrix<T>& x, const std::vector<std::array<int32_t, 2>>& pairs,
                      const PairMlpWeights<T>& w, std::vector<PairTile<T>>& tiles);

// out[B, 1] = sum_f in[b, f]  (the dot-product predictor after gather_hadamard)
template <class T>
void row_sum_forward(Matrix<T>& out, const Matrix<T>& in);

// out[B, F] = a[B, F] (*) b[B, F]
template <class T>
void hadamard_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b);

// out[B, F] = a[B, F] + b[B, F]
template <class T>
void add_forward(Matrix<T>& out, const Matrix<T>& a, const Matrix<T>& b);

// out = s * in
template <class T>
void scale_forward(Matrix<T>& out, const Matrix<T>& in, T s);

// Lists of rows that compete in one softmax each, with a target distribution over every list:
// list g is rows [begin[g], begin[g+1]) of z; q[i] >= 0 sums to 1 over each list; weight[g] > 0.
struct ListwiseTargets {
  std::vector<int32_t> begin;  // [G + 1], begin[0] = 0, begin[G] = B
  std::vector<float> q;        // [B]
  std::vector<float> weight;   // [G]
  size_t lists() const { return weight.size(); }
};

// loss[1, 1] = sum_g weight_g * sum_{i in g} -q_i log softmax_g(z)_i / sum_g weight_g
// (z: [B, 1]): the listwise cross-entropy of each list's softmax against its target
// distribution (ListNet's top-one loss), stable (each list's maximum is subtracted before exp).
template <class T>
void listwise_cross_entropy_forward(Matrix<T>& loss, const Matrix<T>& z, const ListwiseTargets& t);

// One pair's binary cross-entropy with logits, in the stable form
//   max(v, 0) - v y + log(1 + e^-|v|)
template <class T>
inline T bce_term(T v, float y) {
  return std::max(v, T(0)) - v * static_cast<T>(y) + std::log1p(std::exp(-std::abs(v)));
}
// The mean of terms[0, n), summed in order on one thread (the loss's value is the same bit for
// bit however its terms were computed); 0 for none.
template <class T>
inline T mean_in_order(const T* terms, Eigen::Index n) {
  T sum = 0;
  for (Eigen::Index b = 0; b < n; ++b) sum += terms[b];
  return n > 0 ? sum / static_cast<T>(n) : T(0);
}

// loss[1, 1] = mean_b [ max(z_b, 0) - z_b y_b + log(1 + exp(-|z_b|)) ]   (z: [B, 1], y: [B] in {0, 1})
// the numerically stable binary cross-entropy of sigmoid(z).
template <class T>
void bce_with_logits_forward(Matrix<T>& loss, const Matrix<T>& z, const std::vector<float>& y);

// loss[1, 1] = mean_b [ logsumexp_c z[b, c] - z[b, y_b] ]   (z: [B, C], y: [B] class indices)
// the cross-entropy of softmax(z), stable (the row maximum is subtracted before exp).
template <class T>
void softmax_cross_entropy_forward(Matrix<T>& loss, const Matrix<T>& z, const std::vector<int32_t>& y);

}  // namespace gnnav::models
