// The support head as one tiled op (models/support_head.h, Tape::support_head) against the ten
// ops it replaces (gather_rows, dropout, hadamard, linear, bias_add, relu, linear, linear, add),
// bit for bit: the scores and every gradient, with and without dropout, at 1-3 threads, on row
// counts that end a tile with one row or fall short of one. Trained weights are promised the
// same byte for byte across the change; drawing the two masks in the other order, summing a
// gradient over tiles, or multiplying a lone row by the vector kernel fails here.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/models/gat_model.h"
#include "gnnav/models/scoped_threads.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {
namespace support_head_kernel {  // a name of its own: the tests build as one unity source
namespace {

using models::Matrix;

Matrix<float> uniform_matrix(Eigen::Index rows, Eigen::Index cols, Rng& r) {
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(2.0 * r.uniform_double() - 1.0);
  return m;
}

// The head's inputs: 251 encoded categories (thor101's count), `rows` (target, candidate) rows.
struct Inputs {
  Matrix<float> h_t, h_c, w1, b1, w2, holder;
  std::vector<int32_t> targets, candidates;
};

Inputs random_inputs(Eigen::Index rows, Eigen::Index f, Eigen::Index k, Rng& r) {
  Inputs in{uniform_matrix(251, f, r),
            uniform_matrix(251, f, r),
            uniform_matrix(f, k, r),
            uniform_matrix(1, k, r),
            uniform_matrix(k, 1, r),
            uniform_matrix(f, 1, r),
            {},
            {}};
  for (Eigen::Index b = 0; b < rows; ++b) {
    in.targets.push_back(static_cast<int32_t>(r.below(251)));
    in.candidates.push_back(static_cast<int32_t>(r.below(251)));
  }
  return in;
}

// What one pass gives: the scores and the gradients of sum(scores (*) seed).
struct Pass {
  Matrix<float> out, d_h_t, d_h_c, d_w1, d_b1, d_w2, d_holder;
};

using Var = Tape<float>::Var;

// The composed ops, as gat_model.h's score_support had them.
Var composed(Tape<float>& t, Var ht, Var hc, const Inputs& in, const models::SupportHeadVars<Var>& w, float p) {
  const Var hf = t.dropout(t.gather_rows(hc, in.candidates), p);
  const Var z = t.hadamard(t.dropout(t.gather_rows(ht, in.targets), p), hf);
  const Var together = t.linear(t.relu(t.bias_add(t.linear(z, w.w1), w.b1)), w.w2);
  return t.add(together, t.linear(hf, w.holder));
}

// `same`: both sides read h_t (the trainer's case, one encoding).
Pass run_tape(const Inputs& in, bool fused, bool same, bool training, float p, const Matrix<float>& seed) {
  Tape<float> t(training, 7);
  const Var ht = t.variable(in.h_t), hc = same ? ht : t.variable(in.h_c);
  const models::SupportHeadVars<Var> w{t.variable(in.w1), t.variable(in.b1), t.variable(in.w2), t.variable(in.holder)};
  const Var before = t.constant(Matrix<float>::Ones(3, 3));  // a mask drawn before the head's
  (void)t.dropout(before, 0.5f);
  const Var out = fused ? t.support_head(ht, hc, in.targets, in.candidates, w, p) : composed(t, ht, hc, in, w, p);
  t.backward_from(out, seed);
  return {t.value(out), t.grad(ht), t.grad(hc), t.grad(w.w1), t.grad(w.b1), t.grad(w.w2), t.grad(w.holder)};
}

void expect_same(const Pass& got, const Pass& want, const std::string& what) {
  EXPECT_TRUE(got.out == want.out) << what << ": scores";
  EXPECT_TRUE(got.d_h_t == want.d_h_t) << what << ": d h_targets";
  EXPECT_TRUE(got.d_h_c == want.d_h_c) << what << ": d h_candidates";
  EXPECT_TRUE(got.d_w1 == want.d_w1) << what << ": d W1";
  EXPECT_TRUE(got.d_b1 == want.d_b1) << what << ": d b1";
  EXPECT_TRUE(got.d_w2 == want.d_w2) << what << ": d w2";
  EXPECT_TRUE(got.d_holder == want.d_holder) << what << ": d w_holder";
}

TEST(SupportHeadKernel, FusedTapeOpIsTheComposedOpsBitForBit) {
  Rng r(5);
  for (const Eigen::Index rows : {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1025}, Eigen::Index{3073}}) {
    for (const auto& [f, k] : {std::pair<Eigen::Index, Eigen::Index>{64, 64}, {16, 8}}) {
      const Inputs in = random_inputs(rows, f, k, r);
      const Matrix<float> seed = uniform_matrix(rows, 1, r);
      for (const bool same : {true, false})
        for (const auto& [training, p] : {std::pair<bool, float>{true, 0.3f}, {false, 0.3f}, {true, 0.0f}})
          for (const int threads : {1, 2, 3}) {
            // Three threads on a two-core machine wait out each other's barriers: once is enough.
            if (threads == 3 && (rows != 3073 || f != 64 || !training || p == 0.0f)) continue;
            models::ScopedThreads scoped(threads);
            const std::string what = std::to_string(rows) + " rows, F " + std::to_string(f) + ", " +
                                     (same ? "one encoding" : "two encodings") + (training ? ", training" : "") +
                                     ", p " + std::to_string(p) + ", " + std::to_string(threads) + " threads";
            expect_same(run_tape(in, true, same, training, p, seed), run_tape(in, false, same, training, p, seed),
                        what);
          }
    }
  }
}

TEST(SupportHeadKernel, InferenceOpIsTheComposedOpsBitForBit) {
  Rng r(9);
  for (const Eigen::Index rows : {Eigen::Index{1}, Eigen::Index{300}, Eigen::Index{2049}}) {
    const Inputs in = random_inputs(rows, 64, 64, r);
    for (const int threads : {1, 2}) {
      models::ScopedThreads scoped(threads);
      models::PlainContext<float> a, b;
      const models::SupportHeadVars<int> wa{a.constant(in.w1), a.constant(in.b1), a.constant(in.w2),
                                            a.constant(in.holder)};
      const int fused = a.support_head(a.constant(in.h_t), a.constant(in.h_c), in.targets, in.candidates, wa, 0.3f);
      const int ht = b.constant(in.h_t), hf = b.gather_rows(b.constant(in.h_c), in.candidates);
      const int z = b.hadamard(b.gather_rows(ht, in.targets), hf);
      const int together =
          b.linear(b.relu(b.bias_add(b.linear(z, b.constant(in.w1)), b.constant(in.b1))), b.constant(in.w2));
      const int want = b.add(together, b.linear(hf, b.constant(in.holder)));
      EXPECT_TRUE(a.value(fused) == b.value(want)) << rows << " rows, " << threads << " threads";
    }
  }
}

TEST(SupportHeadKernel, TilesCoverTheRowsWithoutALoneRow) {
  for (const Eigen::Index rows : {Eigen::Index{0}, Eigen::Index{1}, Eigen::Index{1023}, Eigen::Index{1024},
                                  Eigen::Index{1025}, Eigen::Index{2048}, Eigen::Index{2049}, Eigen::Index{2050}}) {
    Eigen::Index covered = 0;
    const Eigen::Index count = models::support_tile_count(rows);
    for (Eigen::Index k = 0; k < count; ++k) {
      const Eigen::Index n = models::support_tile_rows(rows, k);
      EXPECT_TRUE(n > 1 || rows == 1) << rows << " rows: tile " << k << " has " << n;
      EXPECT_EQ(k * models::kSupportTile, covered) << rows << " rows: tile " << k << " starts off its multiple";
      covered += n;
    }
    EXPECT_EQ(covered, rows);
  }
}

}  // namespace
}  // namespace support_head_kernel
}  // namespace gnnav::train
