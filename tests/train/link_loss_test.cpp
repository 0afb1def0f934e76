// The fused link loss (train/link_loss.h) against the ops it fuses, bce_with_logits(pair_mlp):
// the same loss and the same gradients bit for bit, whether its backward takes the fused sums
// (d_loss = 1) or recomputes (any other d_loss), on one thread and on three.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/scoped_threads.h"
#include "gnnav/train/tape.h"

namespace gnnav::train {
namespace {

using FM = Matrix<float>;
using FVar = Tape<float>::Var;

FM random_link_matrix(Eigen::Index r, Eigen::Index c, Rng& rng) {
  FM m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(2.0 * rng.uniform_double() - 1.0);
  return m;
}

struct LinkProblem {
  std::vector<std::array<int32_t, 2>> pairs;
  std::vector<float> y;
  std::vector<FM> inputs;  // x, W1, b1, W2, b2
};

// Several tiles and a ragged last one, labels half and half.
LinkProblem make_link_problem() {
  Rng r(21);
  const Eigen::Index n = 50, f = 8, k = 6;
  LinkProblem p;
  p.pairs.resize(static_cast<size_t>(3 * models::kPairTile + 29));
  for (auto& e : p.pairs) e = {static_cast<int32_t>(r.below(n)), static_cast<int32_t>(r.below(n))};
  for (size_t b = 0; b < p.pairs.size(); ++b) p.y.push_back(r.below(2) == 0 ? 0.0f : 1.0f);
  p.inputs = {random_link_matrix(n, f, r), random_link_matrix(f, k, r), random_link_matrix(1, k, r),
              random_link_matrix(k, 1, r), random_link_matrix(1, 1, r)};
  return p;
}

struct LinkOutcome {
  float loss = 0;
  std::vector<FM> grads;
};

// loss = scale * BCE(MLP(pairs), y), backward from it; fused or composed.
LinkOutcome run_link_loss(const LinkProblem& p, bool fused, float scale) {
  Tape<float> t(true, 1);
  std::vector<FVar> v;
  for (const FM& m : p.inputs) v.push_back(t.variable(m));
  FVar loss = fused ? t.pair_mlp_bce(v[0], p.pairs, v[1], v[2], v[3], v[4], p.y)
                    : t.bce_with_logits(t.pair_mlp(v[0], p.pairs, v[1], v[2], v[3], v[4]), p.y);
  if (scale != 1.0f) loss = t.scale(loss, scale);
  t.backward(loss);
  LinkOutcome o{t.value(loss)(0, 0), {}};
  for (FVar x : v) o.grads.push_back(t.grad(x));
  return o;
}

void expect_same_outcome(const LinkOutcome& got, const LinkOutcome& want, const std::string& what) {
  EXPECT_EQ(got.loss, want.loss) << what;
  ASSERT_EQ(got.grads.size(), want.grads.size());
  for (size_t i = 0; i < want.grads.size(); ++i) {
    ASSERT_EQ(got.grads[i].rows(), want.grads[i].rows()) << what << ", input " << i;
    EXPECT_TRUE((got.grads[i].array() == want.grads[i].array()).all()) << what << ", input " << i;
    EXPECT_GT(want.grads[i].norm(), 0.0f) << what << ", input " << i;  // the comparison means something
  }
}

TEST(FusedLinkLoss, TheSameLossAndGradientsAsTheOpsItFuses) {
  const LinkProblem p = make_link_problem();
  for (int threads : {1, 3}) {
    models::ScopedThreads scope(threads);
    for (float scale : {1.0f, 0.37f})
      expect_same_outcome(run_link_loss(p, true, scale), run_link_loss(p, false, scale),
                          std::to_string(threads) + " threads, d_loss " + std::to_string(scale));
  }
}

TEST(FusedLinkLoss, TwoUsesInOnePassKeepTheirOwnState) {
  // The second use must not overwrite what the first left for its backward.
  const LinkProblem p = make_link_problem();
  LinkProblem q = p;
  for (float& y : q.y) y = 1.0f - y;
  auto both = [&](bool fused) {
    Tape<float> t(true, 1);
    std::vector<FVar> v;
    for (const FM& m : p.inputs) v.push_back(t.variable(m));
    auto one = [&](const LinkProblem& s) {
      return fused ? t.pair_mlp_bce(v[0], s.pairs, v[1], v[2], v[3], v[4], s.y)
                   : t.bce_with_logits(t.pair_mlp(v[0], s.pairs, v[1], v[2], v[3], v[4]), s.y);
    };
    const FVar a = one(p);
    const FVar loss = t.add(a, one(q));
    t.backward(loss);
    LinkOutcome o{t.value(loss)(0, 0), {}};
    for (FVar x : v) o.grads.push_back(t.grad(x));
    return o;
  };
  expect_same_outcome(both(true), both(false), "two losses");
}

}  // namespace
}  // namespace gnnav::train
