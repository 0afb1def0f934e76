// The attention's kernels for the default layers' shapes (8 heads x 8 features, 1 head x 64)
// against the general loops they replace, bit for bit: sums kept in registers across a
// destination's edges (aggregate_forward), the 8 heads' dots reduced side by side
// (aggregate_backward's d_alpha), the edge scores' gradients 8 heads at a time. A kernel that
// took a sum's terms in another order, or reduced a dot in another tree, fails here: trained
// weights are promised the same byte for byte across these changes.
#include <gtest/gtest.h>

#include "gnnav/common/random.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/scoped_threads.h"
#include "gnnav/models/weighted_heads.h"
#include "gnnav/train/ops_backward.h"

namespace gnnav::train {
namespace {

// 3,000 nodes (above models::kParallelRows, so the kernels run on the threads) and 40,000
// random directed edges with self loops.
models::MessageGraph random_edges_graph(Rng& r) {
  std::vector<std::array<int32_t, 2>> directed;
  for (int32_t k = 0; k < 40000; ++k)
    directed.push_back({static_cast<int32_t>(r.below(3000)), static_cast<int32_t>(r.below(3000))});
  for (int32_t i = 0; i < 3000; ++i) directed.push_back({i, i});
  models::MessageGraph g;
  g.assign(3000, directed);
  return g;
}

Matrix<float> uniform_matrix(Eigen::Index rows, Eigen::Index cols, Rng& r) {
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(2.0 * r.uniform_double() - 1.0);
  return m;
}

// The general aggregation: every destination's row zeroed, then each edge's weighted source
// added in edge order through the dynamic-width loop.
Matrix<float> aggregate_by_edges(const Matrix<float>& alpha, const Matrix<float>& x, const models::MessageGraph& g) {
  const Eigen::Index heads = alpha.cols(), cols = x.cols();
  Matrix<float> out = Matrix<float>::Zero(g.num_nodes, cols);
  for (int32_t i = 0; i < g.num_nodes; ++i)
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
      models::add_weighted_heads_of<Eigen::Dynamic>(out.data() + Eigen::Index{i} * cols,
                                                    x.data() + Eigen::Index{g.src[k]} * cols,
                                                    alpha.data() + Eigen::Index{k} * heads, heads, cols / heads);
  return out;
}

TEST(AttentionKernels, AggregationInRegistersIsTheSumIntoZeroedRows) {
  Rng r(41);
  const auto g = random_edges_graph(r);
  for (const auto& [heads, f] : {std::pair<int, int>{8, 8}, {1, 64}, {2, 4}}) {
    const Matrix<float> alpha = uniform_matrix(g.num_edges(), heads, r), x = uniform_matrix(g.num_nodes, heads * f, r);
    const Matrix<float> want = aggregate_by_edges(alpha, x, g);
    for (int threads : {1, 2, 3}) {
      models::ScopedThreads scoped(threads);
      Matrix<float> got(5, 5);  // a stale shape: the kernel sizes and writes every row
      models::aggregate_forward(got, alpha, x, g);
      EXPECT_TRUE(got == want) << heads << " x " << f << ", " << threads << " threads";
    }
  }
}

TEST(AttentionKernels, EightHeadDotsAreEigensFixedSizeDots) {
  Rng r(43);
  const auto g = random_edges_graph(r);
  const Matrix<float> alpha = uniform_matrix(g.num_edges(), 8, r), x = uniform_matrix(g.num_nodes, 64, r),
                      d_out = uniform_matrix(g.num_nodes, 64, r), start = uniform_matrix(g.num_edges(), 8, r);
  using Fixed = Eigen::Map<const Eigen::Matrix<float, 1, 8>>;
  for (const Into into : {Into::kStore, Into::kAdd}) {
    Matrix<float> want = start;
    for (int32_t i = 0; i < g.num_nodes; ++i)
      for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
        for (Eigen::Index h = 0; h < 8; ++h) {
          const float dot = Fixed(d_out.data() + Eigen::Index{i} * 64 + h * 8)
                                .dot(Fixed(x.data() + Eigen::Index{g.src[k]} * 64 + h * 8));
          want(k, h) = (into == Into::kStore ? 0.0f : want(k, h)) + dot;
        }
    for (int threads : {1, 3}) {
      models::ScopedThreads scoped(threads);
      Matrix<float> got = start;
      aggregate_backward<float>(&got, nullptr, d_out, alpha, x, g, into);
      EXPECT_TRUE(got == want) << threads << " threads" << (into == Into::kStore ? ", stored" : ", added");
    }
  }
}

TEST(AttentionKernels, EdgeScoreGradientsEightHeadsAtOnceAreTheScalarLoop) {
  Rng r(47);
  const auto g = random_edges_graph(r);
  for (const int heads : {8, 3}) {
    const Matrix<float> d_e = uniform_matrix(g.num_edges(), heads, r), start = uniform_matrix(g.num_nodes, heads, r);
    Matrix<float> want_src = start, want_dst = start;
    for (int32_t k = 0; k < g.num_edges(); ++k)
      for (Eigen::Index h = 0; h < heads; ++h) {
        want_src(g.src[k], h) += d_e(k, h);
        want_dst(g.dst[k], h) += d_e(k, h);
      }
    for (int threads : {1, 3}) {
      models::ScopedThreads scoped(threads);
      Matrix<float> d_src = start, d_dst = start;
      edge_scores_backward<float>(&d_src, &d_dst, d_e, g);
      EXPECT_TRUE(d_src == want_src) << heads << " heads, " << threads << " threads";
      EXPECT_TRUE(d_dst == want_dst) << heads << " heads, " << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace gnnav::train
