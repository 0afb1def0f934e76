#pragma once
// The backward half of every operation in models/ops.h (llm.c style): op_backward(d_inputs...,
// d_out, what the forward saw). Every d_ argument is ACCUMULATED into (+=), because a variable
// may feed several operations; a null pointer means that gradient is not needed. The
// elementwise ops that write all of an input's gradient also take `Into`: kStore when theirs is
// the first contribution of the pass, into a buffer that was not zeroed (one pass over its
// memory instead of a fill, a read and a write; 0 + x is x, so the values are the same). Shapes as in
// ops.h. Sparse ops push gradients back to sources through the graph's source index
// (MessageGraph::by_src), and gathers through a PairIndex, so nothing needs atomics and every
// loop is parallel over output rows.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gnnav/models/message_graph.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/tensor.h"

namespace gnnav::train {

using models::Matrix;
using models::MessageGraph;

enum class Into { kAdd, kStore };  // d += g, or d = g (the first contribution)

// For gathers: which (pair, side) entries read each node, grouped by node (CSR).
struct PairIndex {
  std::vector<int32_t> begin;     // [N+1]
  std::vector<int32_t> entry;     // [occurrences]: 2*b + side
  std::vector<int32_t> row_node;  // built from rows: rows itself (the node each row reads)
  static PairIndex build(int32_t num_nodes, const std::vector<std::array<int32_t, 2>>& pairs);
  static PairIndex build(int32_t num_nodes, const std::vector<int32_t>& rows);  // side always 0
};

// d_in[N, I] += d_out[N, O] W^T;  d_W[I, O] += in^T d_out
template <class T>
void linear_backward(Matrix<T>* d_in, Matrix<T>* d_W, const Matrix<T>& d_out, const Matrix<T>& in, const Matrix<T>& W);

// d_in += d_out;  d_b[1, O] += column sums of d_out
template <class T>
void bias_add_backward(Matrix<T>* d_in, Matrix<T>* d_b, const Matrix<T>& d_out, Into into_in = Into::kAdd);

// d_h[n, h*F+f] += d_s[n, h] a[h, f];  d_a[h, f] += sum_n d_s[n, h] h[n, h*F+f]
template <class T>
void attention_scores_backward(Matrix<T>* d_h, Matrix<T>* d_a, const Matrix<T>& d_s, const Matrix<T>& h,
                               const Matrix<T>& a);

// d_src[j, h] += sum_{k: src[k]=j} d_e[k, h];  d_dst[i, h] += sum_{k in in(i)} d_e[k, h]
template <class T>
void edge_scores_backward(Matrix<T>* d_src, Matrix<T>* d_dst, const Matrix<T>& d_e, const MessageGraph& g);

// d_in += d_out * (in > 0 ? 1 : slope)
template <class T>
void leaky_relu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, T slope, Into into = Into::kAdd);

// d_e[k, h] += alpha[k, h] (d_alpha[k, h] - sum_{k' in in(dst k)} alpha[k', h] d_alpha[k', h])
template <class T>
void edge_softmax_backward(Matrix<T>& d_e, const Matrix<T>& d_alpha, const Matrix<T>& alpha, const MessageGraph& g,
                           Into into = Into::kAdd);

// d_alpha[k, h] += d_out[dst k, head h] . x[src k, head h];
// d_x[j, head h] += sum_{k: src[k]=j} alpha[k, h] d_out[dst k, head h]
template <class T>
void aggregate_backward(Matrix<T>* d_alpha, Matrix<T>* d_x, const Matrix<T>& d_out, const Matrix<T>& alpha,
                        const Matrix<T>& x, const MessageGraph& g, Into into_alpha = Into::kAdd);

// d_in[n, h*F+f] += d_out[n, f] / H
template <class T>
void head_mean_backward(Matrix<T>& d_in, const Matrix<T>& d_out, int heads);

// ELU: d_in += d_out * (in > 0 ? 1 : out + 1);  ReLU: d_in += d_out * (in > 0)
template <class T>
void elu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, const Matrix<T>& out);
template <class T>
void relu_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const Matrix<T>& in, Into into = Into::kAdd);

// d_in += d_out * keep where kept[i] is 1 (models::dropout_forward's mask)
template <class T>
void dropout_backward(Matrix<T>& d_in, const Matrix<T>& d_out, const std::vector<uint8_t>& kept, T keep,
                      Into into = Into::kAdd);

// d_a += d_out[:, :A];  d_b += d_out[:, A:]   (d_a and d_b sized like a and b)
template <class T>
void concat_columns_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out);

// d_x[j] += sum over b with idx[b] = j of d_out[b]
template <class T>
void gather_rows_backward(Matrix<T>& d_x, const Matrix<T>& d_out, const PairIndex& index);

// d_x[j] += sum over (b, side) reading j of d_out[b] (*) x[other side of b]
template <class T>
void gather_hadamard_backward(Matrix<T>& d_x, const Matrix<T>& d_out, const Matrix<T>& x,
                              const std::vector<std::array<int32_t, 2>>& pairs, const PairIndex& index);

// Where pair_mlp_backward adds its gradients (a null pointer: not wanted).
template <class T>
struct PairMlpGrads {
  Matrix<T>* x = nullptr;
  Matrix<T>* w1 = nullptr;
  Matrix<T>* b1 = nullptr;
  Matrix<T>* w2 = nullptr;
  Matrix<T>* b2 = nullptr;
};

// One thread's share of pair_mlp_backward: its tile's activations and gradients, and its sums.
template <class T>
struct PairTileGrads {
  models::PairTile<T> tile;
  Matrix<T> d_pre, d_z;             // [n, K], [n, F]
  Matrix<T> d_x, d_w1, d_b1, d_w2;  // this thread's sums: [N, F], [F, K], [1, K], [K, 1]
  T d_b2 = 0;
};

// The gradients of models::pair_mlp_forward from d_out[B, 1]. Each tile computes its
// activations again (one more product costs less than writing [B, K] out and reading it back):
//   pre = z W1 + b1,  g = d_out[tile],  d_W2 += ReLU(pre)^T g,  d_b2 += sum(g),
//   d_pre = (g W2^T) (*) [pre > 0],  d_b1 += colsum(d_pre),  d_W1 += z^T d_pre,
//   d_z = d_pre W1^T,  d_x[u] += d_z (*) x[v],  d_x[v] += d_z (*) x[u]
// Pairs share nodes, so each thread sums into its own buffers, added up in thread order after.
template <class T>
void pair_mlp_backward(const PairMlpGrads<T>& d, const Matrix<T>& d_out, const Matrix<T>& x,
                       const std::vector<std::array<int32_t, 2>>& pairs, const models::PairMlpWeights<T>& w,
                       std::vector<PairTileGrads<T>>& threads);

// The pieces of pair_mlp_backward, which the fused link loss (link_loss.h) runs in its forward:
// the threads' sums zeroed (sized for x and w), one tile's gradients from d_out[first, first + n)
// into s's sums with s.tile.z and s.tile.pre = ReLU(z W1 + b1) already there, and the first
// `count` threads' sums added to the wanted gradients in thread order.
template <class T>
void zero_pair_mlp_sums(std::vector<PairTileGrads<T>>& threads, const Matrix<T>& x, const models::PairMlpWeights<T>& w);
template <class T>
void pair_mlp_tile_gradients(PairTileGrads<T>& s, const Matrix<T>& d_out, const Matrix<T>& x,
                             const std::vector<std::array<int32_t, 2>>& pairs, Eigen::Index first, Eigen::Index n,
                             const models::PairMlpWeights<T>& w);
template <class T>
void add_pair_mlp_sums(const PairMlpGrads<T>& d, const std::vector<PairTileGrads<T>>& threads, int count,
                       const Matrix<T>& x, const models::PairMlpWeights<T>& w);

// d_in[b, f] += d_out[b, 0]   (d_in sized like in)
template <class T>
void row_sum_backward(Matrix<T>& d_in, const Matrix<T>& d_out);

// d_a += d_out (*) b;  d_b += d_out (*) a   (either may be null: no gradient wanted)
template <class T>
void hadamard_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out, const Matrix<T>& a, const Matrix<T>& b,
                       Into into_a = Into::kAdd, Into into_b = Into::kAdd);

// d_a += d_out;  d_b += d_out   (either may be null)
template <class T>
void add_backward(Matrix<T>* d_a, Matrix<T>* d_b, const Matrix<T>& d_out);

// d_z[i] += d_loss * weight_g * (softmax_g(z)_i * sum_{j in g} q_j - q_i) / sum_g weight_g, i in g
template <class T>
void listwise_cross_entropy_backward(Matrix<T>& d_z, const Matrix<T>& z, const models::ListwiseTargets& t, T d_loss);

// scale * (sigmoid(v) - y): one logit's share of bce_with_logits_backward, scale = d_loss / B
template <class T>
inline T bce_logit_gradient(T v, float y, T scale) {
  const T s = T(1) / (T(1) + std::exp(-v));
  return scale * (s - static_cast<T>(y));
}

// d_z[b] += d_loss * (sigmoid(z_b) - y_b) / B
template <class T>
void bce_with_logits_backward(Matrix<T>& d_z, const Matrix<T>& z, const std::vector<float>& y, T d_loss);

// d_z[b, c] += d_loss * (softmax(z[b])_c - [c == y_b]) / B
template <class T>
void softmax_cross_entropy_backward(Matrix<T>& d_z, const Matrix<T>& z, const std::vector<int32_t>& y, T d_loss);

}  // namespace gnnav::train
