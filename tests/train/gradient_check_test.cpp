// Every op's backward half against central finite differences in double, then the whole
// model (encoder + predictor + loss) with respect to every parameter. Objective: sum(out (*) R)
// with a fixed random R, so every output element counts. For every input tensor the relative
// error |analytic - numeric| / (|analytic| + |numeric|) (vector norms) must be below 1e-6; per
// element, tiny gradients would only measure the finite differences' own round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gnnav/common/random.h"
#include "gnnav/models/gat_model.h"
#include "gnnav/models/goal_model.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/scoped_threads.h"
#include "gnnav/models/weighted_heads.h"
#include "gnnav/train/ops_backward.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {
namespace {

using M = Matrix<double>;
using Var = Tape<double>::Var;
using Builder = std::function<Var(Tape<double>&, const std::vector<Var>&)>;

M random(Eigen::Index r, Eigen::Index c, Rng& rng, double scale = 1.0) {
  M m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * (2.0 * rng.uniform_double() - 1.0);
  return m;
}

const models::MessageGraph& graph() {
  static const auto g =
      models::MessageGraph::from_undirected(6, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {0, 5}, {1, 4}, {0, 3}});
  return g;
}

constexpr double kTolerance = 1e-6;

// Relative error |analytic - numeric| / (|analytic| + |numeric|) with vector norms, per input
// tensor (ops) or over all inputs at once (the whole model, `pooled`). Central differences of
// fourth order, (f(-2h) - 8 f(-h) + 8 f(h) - f(2h)) / 12h with h = 1e-4, keep the numeric side
// accurate to about 1e-12. A tensor whose gradient is zero to round-off on both sides (an
// attention vector the softmax is invariant to) passes.
double worst_relative_error(const Builder& build, const std::vector<M>& inputs, bool pooled = false) {
  Rng rng(99);
  auto forward = [&](const std::vector<M>& in, Tape<double>& t, std::vector<Var>& vars) {
    vars.clear();
    for (const auto& m : in) vars.push_back(t.variable(m));
    return build(t, vars);
  };
  Tape<double> tape;
  std::vector<Var> vars;
  const Var out = forward(inputs, tape, vars);
  const M weights = random(tape.value(out).rows(), tape.value(out).cols(), rng);
  tape.backward_from(out, weights);
  auto f = [&](const std::vector<M>& in) {
    Tape<double> t;
    std::vector<Var> v;
    return (t.value(forward(in, t, v)).array() * weights.array()).sum();
  };
  const double h = 1e-4;
  double worst = 0, diff2 = 0, a2 = 0, n2 = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const M analytic = tape.grad(vars[i]);
    M numeric(analytic.rows(), analytic.cols());
    for (Eigen::Index k = 0; k < inputs[i].size(); ++k) {
      auto at = [&](double delta) {
        std::vector<M> x = inputs;
        x[i].data()[k] += delta;
        return f(x);
      };
      numeric.data()[k] = (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h);
    }
    const double d = (analytic - numeric).norm(), denom = analytic.norm() + numeric.norm();
    diff2 += d * d;
    a2 += analytic.squaredNorm();
    n2 += numeric.squaredNorm();
    const double err = d < 1e-12 ? 0.0 : d / denom;
    if (!pooled && err > kTolerance)
      ADD_FAILURE() << "input " << i << ": relative error " << err << "\nanalytic\n"
                    << analytic << "\nnumeric\n"
                    << numeric;
    worst = std::max(worst, err);
  }
  return pooled ? std::sqrt(diff2) / (std::sqrt(a2) + std::sqrt(n2)) : worst;
}

TEST(GradientCheck, Linear) {
  Rng r(1);
  EXPECT_LT(
      worst_relative_error([](auto& t, auto& v) { return t.linear(v[0], v[1]); }, {random(5, 4, r), random(4, 3, r)}),
      kTolerance);
}

TEST(GradientCheck, BiasAdd) {
  Rng r(2);
  EXPECT_LT(
      worst_relative_error([](auto& t, auto& v) { return t.bias_add(v[0], v[1]); }, {random(5, 3, r), random(1, 3, r)}),
      kTolerance);
}

TEST(GradientCheck, ActivationsAwayFromTheirKinks) {
  Rng r(3);
  M x = random(6, 5, r);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::abs(x.data()[i]) < 0.05) x.data()[i] = 0.3;  // finite differences across a kink mean nothing
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.relu(v[0]); }, {x}), kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.elu(v[0]); }, {x}), kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.leaky_relu(v[0], 0.2f); }, {x}), kTolerance);
}

TEST(GradientCheck, Dropout) {
  Rng r(4);
  // Training mode: a fixed mask (the same seed in every tape), so the op is linear.
  auto build = [](Tape<double>&, const std::vector<Var>& v) { return v[0]; };
  (void)build;
  Tape<double> t(true, 5);
  Var x = t.variable(random(8, 4, r));
  Var y = t.dropout(x, 0.5f);
  M seed = random(8, 4, r);
  t.backward_from(y, seed);
  const M& in = t.value(x);
  const M& out = t.value(y);
  for (Eigen::Index i = 0; i < in.size(); ++i) {
    const double mask = out.data()[i] / in.data()[i];
    EXPECT_TRUE(std::abs(mask) < 1e-12 || std::abs(mask - 2.0) < 1e-12);
    EXPECT_NEAR(t.grad(x).data()[i], seed.data()[i] * mask, 1e-12);
  }
}

// A mask large enough to be drawn in parallel pieces (Tape::draw_mask) is the serial stream's,
// whatever the thread count, and the next mask goes on from where the stream was left.
TEST(TapeDropout, LargeMasksAreTheSerialStreamForAnyThreadCount) {
  const Eigen::Index rows = 300, cols = 301;  // 90,300 draws: above kParallelDraws, not a multiple of the pieces
  const float p = 0.3f;
  Rng serial(11);
  const auto threshold = static_cast<uint64_t>(std::ceil(static_cast<double>(p) * 0x1.0p24));
  std::vector<float> want;
  for (int mask = 0; mask < 2; ++mask)
    for (Eigen::Index i = 0; i < rows * cols; ++i)
      want.push_back((serial.next() >> 40) >= threshold ? 1.0f / (1.0f - p) : 0.0f);
  for (int threads : {1, 2, 3}) {
    models::ScopedThreads scoped(threads);
    Tape<float> t(true, 11);
    const Tape<float>::Var x = t.constant(Matrix<float>::Ones(rows, cols));
    const Tape<float>::Var a = t.dropout(x, p), b = t.dropout(x, p);
    for (Eigen::Index i = 0; i < rows * cols; ++i) {
      ASSERT_EQ(t.value(a).data()[i], want[static_cast<size_t>(i)]) << threads << " threads, draw " << i;
      ASSERT_EQ(t.value(b).data()[i], want[static_cast<size_t>(rows * cols + i)]) << threads << " threads, draw " << i;
    }
  }
}

// The loss, the attention's LeakyReLU, the edge softmax and the ELU, and the LeakyReLU's and
// ELU's gradients, split their elements across the threads from 65,536 on: their values must be one thread's, bit for
// bit, for any count (the weights of a training run depend on it). 150,001 logits and edges, a count that splits
// unevenly.
TEST(TapeThreads, LossLeakyReluAndEdgeSoftmaxGiveOneThreadsValues) {
  Rng r(17);
  const Eigen::Index n = 150001;
  Matrix<float> z(n, 1);
  std::vector<float> y(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    z(i, 0) = static_cast<float>(8.0 * r.uniform_double() - 4.0);
    y[static_cast<size_t>(i)] = r.uniform_double() < 0.5 ? 1.0f : 0.0f;
  }
  std::vector<std::array<int32_t, 2>> directed;
  for (Eigen::Index k = 0; k < n; ++k)
    directed.push_back({static_cast<int32_t>(k % 997), static_cast<int32_t>(k % 13)});
  models::MessageGraph g;
  g.assign(997, directed);
  Matrix<float> e(n, 3);
  for (Eigen::Index i = 0; i < e.size(); ++i) e.data()[i] = static_cast<float>(6.0 * r.uniform_double() - 3.0);
  struct Values {
    Matrix<float> loss, d_z, leaky, alpha, d_leaky, elu, d_elu;
  };
  const auto run = [&](int threads) {
    models::ScopedThreads scoped(threads);
    Values v;
    models::bce_with_logits_forward(v.loss, z, y);
    v.d_z.setZero(n, 1);
    bce_with_logits_backward(v.d_z, z, y, 1.0f);
    models::leaky_relu_forward(v.leaky, e, 0.2f);
    models::edge_softmax_forward(v.alpha, e, g);
    v.d_leaky = v.alpha;  // accumulated into, as the tape does
    leaky_relu_backward(v.d_leaky, v.leaky, e, 0.2f);
    models::elu_forward(v.elu, e);
    v.d_elu = v.leaky;
    elu_backward(v.d_elu, v.alpha, e, v.elu);
    return v;
  };
  const Values one = run(1);
  for (int threads : {2, 3}) {
    const Values v = run(threads);
    EXPECT_EQ(v.loss(0, 0), one.loss(0, 0)) << threads << " threads";
    EXPECT_TRUE(v.d_z == one.d_z) << threads << " threads";
    EXPECT_TRUE(v.leaky == one.leaky) << threads << " threads";
    EXPECT_TRUE(v.alpha == one.alpha) << threads << " threads";
    EXPECT_TRUE(v.d_leaky == one.d_leaky) << threads << " threads";
    EXPECT_TRUE(v.elu == one.elu) << threads << " threads";
    EXPECT_TRUE(v.d_elu == one.d_elu) << threads << " threads";
  }
}

// The aggregation's source gradient scans the edges in id order, each thread adding those of
// its own sources: every d_x[j] must take its edges in by_src order, the sums of the walk by
// source bit for bit, for any thread count. 3,001 nodes (above kParallelRows), 8 heads of 8.
TEST(TapeThreads, AggregationSourceGradientIsTheWalkBySource) {
  Rng r(23);
  const int32_t n = 3001;
  const Eigen::Index heads = 8, f = 8;
  std::vector<std::array<int32_t, 2>> directed;
  for (int32_t k = 0; k < 40000; ++k)
    directed.push_back({static_cast<int32_t>(r.below(n)), static_cast<int32_t>(r.below(n))});
  models::MessageGraph g;
  g.assign(n, directed);
  Matrix<float> alpha(g.num_edges(), heads), x(n, heads * f), d_out(n, heads * f), start(n, heads * f);
  for (Matrix<float>* m : {&alpha, &x, &d_out, &start})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(2.0 * r.uniform_double() - 1.0);
  Matrix<float> want = start;
  for (int32_t j = 0; j < n; ++j)
    for (int32_t t = g.src_begin[j]; t < g.src_begin[j + 1]; ++t) {
      const int32_t k = g.by_src[t];
      models::add_weighted_heads(want.data() + Eigen::Index{j} * x.cols(),
                                 d_out.data() + Eigen::Index{g.dst[k]} * x.cols(),
                                 alpha.data() + Eigen::Index{k} * heads, heads, f);
    }
  for (int threads : {1, 2, 3}) {
    models::ScopedThreads scoped(threads);
    Matrix<float> d_x = start;
    aggregate_backward<float>(nullptr, &d_x, d_out, alpha, x, g);
    EXPECT_TRUE(d_x == want) << threads << " threads";
  }
}

// Gathers into few rows and a bias's gradient split their columns across the threads
// (for_column_ranges): each column's sums keep their order, one thread's values bit for bit.
// 300 rows gathered 30,000 times, 64 columns (the support head's shape), and 48 (three granules).
TEST(TapeThreads, ColumnSplitGradientsGiveOneThreadsValues) {
  for (const Eigen::Index cols : {Eigen::Index{64}, Eigen::Index{48}}) {
    Rng r(29);
    const int32_t n = 300;
    std::vector<std::array<int32_t, 2>> pairs;
    std::vector<int32_t> rows;
    for (int32_t b = 0; b < 30000; ++b) {
      pairs.push_back({static_cast<int32_t>(r.below(n)), static_cast<int32_t>(r.below(n))});
      rows.push_back(static_cast<int32_t>(r.below(n)));
    }
    const PairIndex by_pair = PairIndex::build(n, pairs), by_row = PairIndex::build(n, rows);
    Matrix<float> x(n, cols), d_out(30000, cols);
    for (Matrix<float>* m : {&x, &d_out})
      for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(2.0 * r.uniform_double() - 1.0);
    const auto run = [&](int threads) {
      models::ScopedThreads scoped(threads);
      std::array<Matrix<float>, 3> g{x, x, Matrix<float>::Ones(1, cols)};
      gather_rows_backward(g[0], d_out, by_row);
      gather_hadamard_backward(g[1], d_out, x, pairs, by_pair);
      bias_add_backward<float>(nullptr, &g[2], d_out);
      return g;
    };
    const auto one = run(1);
    for (int threads : {2, 3}) {
      const auto g = run(threads);
      for (size_t i = 0; i < g.size(); ++i)
        EXPECT_TRUE(g[i] == one[i]) << "gradient " << i << ", " << cols << " columns, " << threads << " threads";
    }
  }
}

// The loop by head over an [E, heads] matrix, as edge_softmax_backward ran before it took 8 heads
// at once (and still runs for other counts).
void softmax_backward_by_head(Matrix<float>& d_e, const Matrix<float>& d_alpha, const Matrix<float>& alpha,
                              const models::MessageGraph& g, Into into) {
  for (int32_t i = 0; i < g.num_nodes; ++i) {
    const int32_t b = g.dst_begin[i], end = g.dst_begin[i + 1];
    for (Eigen::Index h = 0; h < alpha.cols(); ++h) {
      float dot = 0;
      for (int32_t k = b; k < end; ++k) dot += alpha(k, h) * d_alpha(k, h);
      if (into == Into::kStore)
        for (int32_t k = b; k < end; ++k) d_e(k, h) = 0.0f + alpha(k, h) * (d_alpha(k, h) - dot);
      else
        for (int32_t k = b; k < end; ++k) d_e(k, h) += alpha(k, h) * (d_alpha(k, h) - dot);
    }
  }
}

// The softmax's gradient stores 8 heads at once with the loops over heads vectorised: the
// values must be the loop by head's, bit for bit, on one thread and on three (and the added
// case, which runs by head, too).
TEST(EdgeSoftmaxBackward, EightHeadsAtOnceAreTheLoopByHead) {
  Rng r(31);
  std::vector<std::array<int32_t, 2>> directed;
  for (int32_t k = 0; k < 40000; ++k)
    directed.push_back({static_cast<int32_t>(r.below(3000)), static_cast<int32_t>(r.below(3000))});
  models::MessageGraph g;
  g.assign(3000, directed);
  Matrix<float> e(g.num_edges(), 8), d_alpha(g.num_edges(), 8), start(g.num_edges(), 8), alpha;
  for (Matrix<float>* m : {&e, &d_alpha, &start})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(4.0 * r.uniform_double() - 2.0);
  models::edge_softmax_forward(alpha, e, g);
  for (const Into into : {Into::kStore, Into::kAdd}) {
    Matrix<float> want = start;
    softmax_backward_by_head(want, d_alpha, alpha, g, into);
    for (int threads : {1, 3}) {
      models::ScopedThreads scoped(threads);
      Matrix<float> got = start;
      edge_softmax_backward(got, d_alpha, alpha, g, into);
      EXPECT_TRUE(got == want) << threads << " threads" << (into == Into::kStore ? ", stored" : ", added");
    }
  }
}

TEST(GradientCheck, AttentionScoresAndEdgeScores) {
  Rng r(5);
  const int heads = 3, f = 2;
  EXPECT_LT(worst_relative_error([&](auto& t, auto& v) { return t.attention_scores(v[0], v[1]); },
                                 {random(6, heads * f, r), random(heads, f, r)}),
            kTolerance);
  EXPECT_LT(worst_relative_error([&](auto& t, auto& v) { return t.edge_scores(v[0], v[1], graph()); },
                                 {random(6, heads, r), random(6, heads, r)}),
            kTolerance);
}

TEST(GradientCheck, EdgeSoftmax) {
  Rng r(6);
  EXPECT_LT(worst_relative_error([&](auto& t, auto& v) { return t.edge_softmax(v[0], graph(), 0); },
                                 {random(graph().num_edges(), 3, r, 2.0)}),
            kTolerance);
}

TEST(GradientCheck, Aggregate) {
  Rng r(7);
  EXPECT_LT(worst_relative_error([&](auto& t, auto& v) { return t.aggregate(v[0], v[1], graph()); },
                                 {random(graph().num_edges(), 2, r), random(6, 2 * 3, r)}),
            kTolerance);
}

TEST(GradientCheck, HeadMeanAndConcat) {
  Rng r(8);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.head_mean(v[0], 4); }, {random(5, 12, r)}),
            kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.concat_columns(v[0], v[1]); },
                                 {random(5, 3, r), random(5, 2, r)}),
            kTolerance);
}

TEST(GradientCheck, GathersAndRowSum) {
  Rng r(9);
  static const std::vector<std::array<int32_t, 2>> pairs = {{0, 1}, {2, 2}, {3, 0}, {1, 4}, {0, 1}};
  static const std::vector<int32_t> rows = {4, 0, 0, 2};
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.gather_hadamard(v[0], pairs); }, {random(5, 3, r)}),
            kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.gather_rows(v[0], rows); }, {random(5, 3, r)}),
            kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.row_sum(v[0]); }, {random(5, 3, r)}), kTolerance);
}

TEST(GradientCheck, PairMlp) {
  // The tiled predictor op on a batch of one tile, every input at once (x, W1, b1, W2, b2).
  Rng r(14);
  static const std::vector<std::array<int32_t, 2>> pairs = {{0, 1}, {2, 3}, {3, 0}, {1, 4}, {0, 1}, {4, 2}};
  auto build = [](auto& t, auto& v) { return t.pair_mlp(v[0], pairs, v[1], v[2], v[3], v[4]); };
  EXPECT_LT(worst_relative_error(build,
                                 {random(5, 3, r), random(3, 4, r), random(1, 4, r), random(4, 1, r), random(1, 1, r)}),
            kTolerance);
}

// logits = ReLU((x_u (*) x_v) W1 + b1) W2 + b2 with the ops one by one.
Var composed_pair_mlp(Tape<double>& t, const std::vector<Var>& v, const std::vector<std::array<int32_t, 2>>& pairs) {
  const Var hidden = t.relu(t.bias_add(t.linear(t.gather_hadamard(v[0], pairs), v[1]), v[2]));
  return t.bias_add(t.linear(hidden, v[3]), v[4]);
}

TEST(TapePairMlp, AnEmptyBatch) {
  Rng r(17);
  static const std::vector<std::array<int32_t, 2>> none;
  Tape<double> t;
  std::vector<Var> v;
  for (const M& m : {random(4, 3, r), random(3, 2, r), random(1, 2, r), random(2, 1, r), random(1, 1, r)})
    v.push_back(t.variable(m));
  const Var out = t.pair_mlp(v[0], none, v[1], v[2], v[3], v[4]);
  EXPECT_EQ(t.value(out).rows(), 0);
  t.backward_from(out, M(0, 1));
  EXPECT_EQ(t.grad(v[1]).norm(), 0.0);
  EXPECT_EQ(t.grad(v[0]).rows(), 4);
}

TEST(TapePairMlp, TilesOnThreadsMatchTheComposedOps) {
  // Several tiles, a ragged last one, on one and on three threads: the same logits and
  // gradients as the ops composed (to the rounding of the sums' other order).
  Rng r(15);
  const Eigen::Index n = 40, f = 6, k = 5;
  std::vector<std::array<int32_t, 2>> pairs(static_cast<size_t>(3 * models::kPairTile + 17));
  for (auto& p : pairs) p = {static_cast<int32_t>(r.below(n)), static_cast<int32_t>(r.below(n))};
  const std::vector<M> in = {random(n, f, r), random(f, k, r), random(1, k, r), random(k, 1, r), random(1, 1, r)};
  const M seed = random(static_cast<Eigen::Index>(pairs.size()), 1, r);
  auto run = [&](bool tiled, std::vector<M>& grads) {
    Tape<double> t;
    std::vector<Var> v;
    for (const auto& m : in) v.push_back(t.variable(m));
    const Var out = tiled ? t.pair_mlp(v[0], pairs, v[1], v[2], v[3], v[4]) : composed_pair_mlp(t, v, pairs);
    t.backward_from(out, seed);
    grads.clear();
    for (Var x : v) grads.push_back(t.grad(x));
    return M(t.value(out));
  };
  std::vector<M> want, got;
  const M expected = run(false, want);
  for (int threads : {1, 3}) {
    models::ScopedThreads scope(threads);
    const M logits = run(true, got);
    EXPECT_LT((logits - expected).norm(), 1e-12 * expected.norm()) << threads << " threads";
    for (size_t i = 0; i < in.size(); ++i)
      EXPECT_LT((got[i] - want[i]).norm(), 1e-12 * want[i].norm()) << "input " << i << ", " << threads << " threads";
  }
}

TEST(GradientCheck, BceWithLogits) {
  Rng r(10);
  static const std::vector<float> y = {1, 0, 1, 1, 0, 0, 1};
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.bce_with_logits(v[0], y); }, {random(7, 1, r, 4.0)}),
            kTolerance);
}

TEST(GradientCheck, SoftmaxCrossEntropy) {
  Rng r(13);
  static const std::vector<int32_t> y = {0, 3, 2, 2, 1};
  EXPECT_LT(
      worst_relative_error([](auto& t, auto& v) { return t.softmax_cross_entropy(v[0], y); }, {random(5, 4, r, 3.0)}),
      kTolerance);
}

TEST(GradientCheck, HadamardAndAdd) {
  Rng r(15);
  EXPECT_LT(
      worst_relative_error([](auto& t, auto& v) { return t.hadamard(v[0], v[1]); }, {random(5, 3, r), random(5, 3, r)}),
      kTolerance);
  EXPECT_LT(
      worst_relative_error([](auto& t, auto& v) { return t.add(v[0], v[1]); }, {random(5, 3, r), random(5, 3, r)}),
      kTolerance);
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.scale(v[0], -0.7f); }, {random(5, 3, r)}), kTolerance);
}

TEST(GradientCheck, AVariableThatFeedsSeveralOps) {
  // The first backward contribution to a gradient is stored into memory that was not zeroed
  // (Into::kStore), the later ones add to it: a square, and one input through three ops.
  Rng r(16);
  M x = random(5, 3, r);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::abs(x.data()[i]) < 0.05) x.data()[i] = 0.4;  // away from ReLU's kink
  EXPECT_LT(worst_relative_error([](auto& t, auto& v) { return t.hadamard(v[0], v[0]); }, {x}), kTolerance);
  EXPECT_LT(worst_relative_error(
                [](auto& t, auto& v) { return t.add(t.hadamard(t.relu(v[0]), v[0]), t.bias_add(v[0], v[1])); },
                {x, random(1, 3, r)}),
            kTolerance);
}

// Three lists of different lengths, target distributions with zeros, unequal list weights.
TEST(GradientCheck, ListwiseCrossEntropy) {
  Rng r(16);
  static const models::ListwiseTargets t{
      {0, 3, 4, 8}, {0.5f, 0.5f, 0.0f, 1.0f, 0.1f, 0.0f, 0.6f, 0.3f}, {1.0f, 0.5f, 2.0f}};
  EXPECT_LT(worst_relative_error([](auto& tp, auto& v) { return tp.listwise_cross_entropy(v[0], t); },
                                 {random(8, 1, r, 3.0)}),
            kTolerance);
}

// The whole model, every parameter, in each feature mode and with both predictors.
void check_model(models::ModelConfig c) {
  Rng r(11);
  c.num_nodes = 6;
  c.glove_dim = 5;
  c.learned_dim = 3;
  c.layers = {{3, 2, true, true}, {2, 4, false, false}};
  c.predictor_hidden = 5;
  models::ModelParameters p(c);
  for (float& v : p.values) v = static_cast<float>(r.uniform_double() - 0.5);
  const M glove = random(6, c.glove_dim, r);
  static const std::vector<std::array<int32_t, 2>> pairs = {{0, 1}, {2, 5}, {3, 4}, {1, 3}, {0, 2}, {4, 5}};
  static const std::vector<float> y = {1, 0, 1, 0, 1, 1};
  // The parameters become the checked inputs, in layout order, plus the features.
  std::vector<M> inputs;
  for (const auto& t : p.layout.tensors()) inputs.push_back(p.tensor(t.name).cast<double>());
  inputs.push_back(glove);
  const auto& layout = p.layout;
  auto build = [&](Tape<double>& t, const std::vector<Var>& v) {
    models::ParameterVars<Var> pv;
    size_t i = 0;
    auto next = [&](const std::string& expect) {
      EXPECT_EQ(layout.tensors()[i].name, expect);
      return v[i++];
    };
    if (c.uses_learned()) pv.embedding = next("embedding");
    for (size_t l = 0; l < c.layers.size(); ++l) {
      const std::string pre = "gat." + std::to_string(l) + ".";
      pv.lin.push_back(next(pre + "lin.weight"));
      pv.att_src.push_back(next(pre + "att_src"));
      pv.att_dst.push_back(next(pre + "att_dst"));
      pv.bias.push_back(next(pre + "bias"));
    }
    if (c.predictor == models::ModelConfig::Predictor::kMlp) {
      pv.fc1_w = next("predictor.fc1.weight");
      pv.fc1_b = next("predictor.fc1.bias");
      pv.fc2_w = next("predictor.fc2.weight");
      pv.fc2_b = next("predictor.fc2.bias");
    }
    if (c.has_support_head()) {
      pv.support_fc1_w = next("support.fc1.weight");
      pv.support_fc1_b = next("support.fc1.bias");
      pv.support_fc2_w = next("support.fc2.weight");
      pv.support_holder = next("support.holder.weight");
    }
    const Var x = models::node_features(t, c, pv, v.back());
    const Var h = models::encode(t, c, pv, x, graph());
    const Var link = t.bce_with_logits(models::score_pairs(t, c, pv, h, pairs), y);
    if (!c.has_support_head()) return link;
    // Targets from an edgeless encoding, candidates from the graph's (both shapes are allowed).
    static const models::MessageGraph alone = models::MessageGraph::from_undirected(6, {});
    static const std::vector<int32_t> targets = {0, 0, 0, 3, 3}, candidates = {1, 2, 4, 1, 5};
    static const models::ListwiseTargets lists{{0, 3, 5}, {0.7f, 0.3f, 0.0f, 0.2f, 0.8f}, {1.0f, 2.0f}};
    const Var s = models::score_support(t, c, pv, models::encode(t, c, pv, x, alone), h, targets, candidates);
    return t.add(link, t.listwise_cross_entropy(s, lists));
  };
  EXPECT_LT(worst_relative_error(build, inputs, /*pooled=*/true), kTolerance) << models::features_name(c.features);
}

TEST(GradientCheck, WholeModelGlove) { check_model({}); }

TEST(GradientCheck, WholeModelWithSupportHead) {
  models::ModelConfig c;
  c.features = models::ModelConfig::Features::kGloveAndLearned;
  c.support_hidden = 4;
  check_model(c);
}

TEST(GradientCheck, WholeModelLearnedAndDot) {
  models::ModelConfig c;
  c.features = models::ModelConfig::Features::kGloveAndLearned;
  check_model(c);
  c.features = models::ModelConfig::Features::kLearned;
  c.predictor = models::ModelConfig::Predictor::kDot;
  check_model(c);
}

// The goal parser's model, every parameter and the token vectors, through its three losses: the
// task's cross-entropy and the two pointers' (one target spread over two words).
TEST(GradientCheck, WholeGoalModel) {
  Rng r(15);  // (seed 14 puts a pre-activation within the differences' step of an ELU or LeakyReLU kink)
  models::GoalModelConfig c;
  c.token_dim = 4;
  c.hidden = 3;
  c.slot_features = 2;
  c.key_dim = 2;
  models::GoalParameters p(c);
  for (float& v : p.values) v = static_cast<float>(r.uniform_double() - 0.5);
  // Two sentences of 3 and 2 words.
  const auto batch =
      models::GoalBatch::from_sentences({random(3, 4, r).cast<float>(), random(2, 4, r).cast<float>()}, 4);
  static const std::vector<int32_t> tasks = {0, 3};
  models::ListwiseTargets objects, subjects;  // candidates: 3 words + own, 2 words + own
  objects.begin = subjects.begin = batch.pointer_begin;
  objects.q = {0, 1, 0, 0, 0.5f, 0.5f, 0};
  subjects.q = {0, 0, 0, 1, 0, 0, 1};
  objects.weight = subjects.weight = {1, 1};
  std::vector<M> inputs;
  for (const auto& t : p.layout.tensors()) inputs.push_back(p.tensor(t.name).cast<double>());
  inputs.push_back(batch.x.cast<double>());
  auto build = [&](Tape<double>& t, const std::vector<Var>& v) {
    models::GoalParamVars<Var> pv;
    pv.ctx1_w = v[0], pv.ctx1_b = v[1], pv.ctx2_w = v[2], pv.ctx2_b = v[3], pv.pool = v[4], pv.att_src = v[5],
    pv.att_dst = v[6];
    pv.task_w = v[7], pv.task_b = v[8];
    for (size_t k = 0; k < 2; ++k) pv.key[k] = v[9 + 3 * k], pv.query[k] = v[10 + 3 * k], pv.word[k] = v[11 + 3 * k];
    const auto out = models::goal_forward(t, pv, v.back(), batch);
    return t.add(t.softmax_cross_entropy(out.task, tasks), t.add(t.listwise_cross_entropy(out.pointers[0], objects),
                                                                 t.listwise_cross_entropy(out.pointers[1], subjects)));
  };
  EXPECT_EQ(p.layout.tensors()[9].name, "ptr.object.key");
  EXPECT_EQ(p.layout.tensors()[14].name, "ptr.subject.word");
  EXPECT_LT(worst_relative_error(build, inputs, /*pooled=*/true), kTolerance);
}

TEST(GradientCheck, PlainContextMatchesTheTape) {
  // The robot's forward (PlainContext) and the trainer's (Tape) give the same numbers.
  Rng r(12);
  models::ModelConfig c;
  c.glove_dim = 7;
  models::ModelParameters p(c);
  for (float& v : p.values) v = static_cast<float>(0.3 * (r.uniform_double() - 0.5));
  const Matrix<float> x = random(6, 7, r).cast<float>();
  static const std::vector<std::array<int32_t, 2>> pairs = {{0, 1}, {2, 5}, {3, 4}};
  models::PlainContext<float> plain;
  auto pv = models::bind_parameters(plain, p);
  const Matrix<float> a =
      plain.value(models::score_pairs(plain, c, pv, models::encode(plain, c, pv, plain.constant(x), graph()), pairs));
  Tape<float> tape;
  auto tv = models::bind_parameters(tape, p);
  const auto h = models::encode(tape, c, tv, tape.constant(x), graph());
  const Matrix<float>& b = tape.value(models::score_pairs(tape, c, tv, h, pairs));
  ASSERT_EQ(a.rows(), 3);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace gnnav::train
