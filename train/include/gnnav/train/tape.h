#pragma once
// Reverse-mode automatic differentiation at the level of tensors (micrograd's idea, with
// matrices instead of scalars). Each operation runs its forward function from models/ops.h,
// stores the result as a new node, and records a closure that calls the matching backward
// function from ops_backward.h. backward() seeds d(loss)/d(loss) = 1 and runs the closures in
// reverse order, accumulating every node's gradient. Tape<T> offers the same operations as
// models::PlainContext<T>, so models::encode/score_pairs run on either unchanged.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/common/rng_jump.h"
#include "gnnav/common/rng_lanes.h"
#include "gnnav/models/element_ranges.h"
#include "gnnav/models/gat_model.h"
#include "gnnav/models/parameters.h"
#include "gnnav/train/link_loss.h"
#include "gnnav/train/ops_backward.h"
#include "gnnav/train/support_head_backward.h"

namespace gnnav::train {

template <class T>
class Tape {
 public:
  using Var = int;

  // Dropout is active only when training; masks come from `rng`.
  explicit Tape(bool training = false, uint64_t seed = 0) : training_(training), rng_(seed) {}

  Var constant(Matrix<T> value) { return push(std::move(value), false); }
  Var variable(Matrix<T> value) { return push(std::move(value), true); }
  // Copies into the slot's existing memory (no allocation when the shape repeats).
  template <class Expr>
  Var constant_from(const Expr& value) {
    const Var v = next_slot(false);
    nodes_[static_cast<size_t>(v)].value = value;
    return v;
  }
  // A model parameter: a variable remembered by name, so its gradient can be collected.
  Var parameter(const std::string& name, const models::ConstMatrixMap<float>& value) {
    const Var v = next_slot(true);
    nodes_[static_cast<size_t>(v)].value = value.template cast<T>();
    params_[name] = v;
    return v;
  }
  const std::unordered_map<std::string, Var>& parameters() const { return params_; }

  const Matrix<T>& value(Var v) const { return nodes_[static_cast<size_t>(v)].value; }

  // Forgets every node and step but keeps their memory for the next pass (see next_slot).
  void reset(uint64_t seed) {
    used_ = masks_used_ = link_losses_used_ = supports_used_ = 0;
    backward_.clear();
    params_.clear();
    rng_ = Rng(seed);
    ++generation_;
  }
  // The gradient of the last backward() with respect to v (zeros if v did not matter).
  const Matrix<T>& grad(Var v) { return grad_ref(v); }
  bool requires_grad(Var v) const { return nodes_[static_cast<size_t>(v)].requires_grad; }
  // Every parameter's gradient of the last backward() in one flat buffer laid out like the
  // parameters themselves (llm.c's grads_memory beside params_memory), the shape an optimiser
  // steps over. Each tensor of `layout` must have been bound with parameter().
  void gradients_into(const models::ParameterLayout& layout, std::vector<T>& flat) {
    flat.resize(layout.total());
    for (const auto& spec : layout.tensors()) {
      const Matrix<T>& g = grad_ref(params_.at(spec.name));
      std::copy(g.data(), g.data() + g.size(), flat.begin() + static_cast<std::ptrdiff_t>(spec.offset));
    }
  }

  // Runs the recorded backward functions from `loss` (a [1, 1] node).
  void backward(Var loss) { backward_from(loss, Matrix<T>::Ones(1, 1)); }
  // The same from any node, with its gradient seeded to `seed` (same shape): the gradient of
  // sum(out (*) seed). Gradient checks use it.
  void backward_from(Var out, const Matrix<T>& seed) {
    grad_ref(out) = seed;
    for (auto it = backward_.rbegin(); it != backward_.rend(); ++it)
      if (it->output <= out) it->fn();
  }

  // --- operations (shapes in models/ops.h) ---
  Var linear(Var x, Var w) {
    return record([&](Matrix<T>& o) { models::linear_forward(o, value(x), value(w)); }, {x, w},
                  [this, x, w](Var out) { linear_backward(need(x), need(w), grad_ref(out), value(x), value(w)); });
  }
  Var bias_add(Var x, Var b) {
    return record([&](Matrix<T>& o) { models::bias_add_forward(o, value(x), value(b)); }, {x, b},
                  [this, x, b](Var out) {
                    Into into = Into::kAdd;
                    Matrix<T>* d_x = need_into(x, into);
                    bias_add_backward(d_x, need(b), grad_ref(out), into);
                  });
  }
  Var attention_scores(Var h, Var a) {
    return record(
        [&](Matrix<T>& o) { models::attention_scores_forward(o, value(h), value(a)); }, {h, a},
        [this, h, a](Var out) { attention_scores_backward(need(h), need(a), grad_ref(out), value(h), value(a)); });
  }
  Var edge_scores(Var s, Var d, const models::MessageGraph& g) {
    return record([&](Matrix<T>& o) { models::edge_scores_forward(o, value(s), value(d), g); }, {s, d},
                  [this, s, d, &g](Var out) { edge_scores_backward(need(s), need(d), grad_ref(out), g); });
  }
  Var leaky_relu(Var x, float slope) {
    return record([&](Matrix<T>& o) { models::leaky_relu_forward(o, value(x), static_cast<T>(slope)); }, {x},
                  [this, x, slope](Var out) {
                    Into into = Into::kAdd;
                    if (Matrix<T>* d_x = need_into(x, into))
                      leaky_relu_backward(*d_x, grad_ref(out), value(x), static_cast<T>(slope), into);
                  });
  }
  Var edge_softmax(Var e, const models::MessageGraph& g, int /*layer*/) {
    return record([&](Matrix<T>& o) { models::edge_softmax_forward(o, value(e), g); }, {e},
                  [this, e, &g](Var out) {
                    Into into = Into::kAdd;
                    if (Matrix<T>* d_e = need_into(e, into))
                      edge_softmax_backward(*d_e, grad_ref(out), value(out), g, into);
                  });
  }
  Var dropout(Var x, float p) {
    if (!training_ || p <= 0.0f) return x;
    const size_t m = new_mask(static_cast<size_t>(value(x).size()), p);
    const T keep = keep_scale(p);
    return record([&](Matrix<T>& o) { models::dropout_forward(o, value(x), masks_[m], keep); }, {x},
                  [this, x, m, keep](Var out) {
                    Into into = Into::kAdd;
                    Matrix<T>& d_x = *need_into(x, into);
                    dropout_backward(d_x, grad_ref(out), masks_[m], keep, into);
                  });
  }
  Var aggregate(Var alpha, Var x, const models::MessageGraph& g) {
    return record([&](Matrix<T>& o) { models::aggregate_forward(o, value(alpha), value(x), g); }, {alpha, x},
                  [this, alpha, x, &g](Var out) {
                    Into into = Into::kAdd;
                    Matrix<T>* d_alpha = need_into(alpha, into);  // before x's: when alpha is x, x's adds to it
                    aggregate_backward(d_alpha, need(x), grad_ref(out), value(alpha), value(x), g, into);
                  });
  }
  Var head_mean(Var x, int heads) {
    return record([&](Matrix<T>& o) { models::head_mean_forward(o, value(x), heads); }, {x},
                  [this, x, heads](Var out) { head_mean_backward(grad_ref(x), grad_ref(out), heads); });
  }
  Var elu(Var x) {
    return record([&](Matrix<T>& o) { models::elu_forward(o, value(x)); }, {x},
                  [this, x](Var out) { elu_backward(grad_ref(x), grad_ref(out), value(x), value(out)); });
  }
  Var relu(Var x) {
    return record([&](Matrix<T>& o) { models::relu_forward(o, value(x)); }, {x},
                  [this, x](Var out) {
                    Into into = Into::kAdd;
                    Matrix<T>& d_x = *need_into(x, into);
                    relu_backward(d_x, grad_ref(out), value(x), into);
                  });
  }
  Var concat_columns(Var a, Var b) {
    return record([&](Matrix<T>& o) { models::concat_columns_forward(o, value(a), value(b)); }, {a, b},
                  [this, a, b](Var out) { concat_columns_backward(need(a), need(b), grad_ref(out)); });
  }
  Var gather_rows(Var x, const std::vector<int32_t>& idx) {
    auto index = std::make_shared<PairIndex>(PairIndex::build(static_cast<int32_t>(value(x).rows()), idx));
    return record([&](Matrix<T>& o) { models::gather_rows_forward(o, value(x), idx); }, {x},
                  [this, x, index](Var out) { gather_rows_backward(grad_ref(x), grad_ref(out), *index); });
  }
  Var gather_hadamard(Var x, const std::vector<std::array<int32_t, 2>>& pairs) {
    return record([&](Matrix<T>& o) { models::gather_hadamard_forward(o, value(x), pairs); }, {x},
                  [this, x, &pairs](Var out) {
                    const PairIndex index = PairIndex::build(static_cast<int32_t>(value(x).rows()), pairs);
                    gather_hadamard_backward(grad_ref(x), grad_ref(out), value(x), pairs, index);
                  });
  }
  // `pairs` must outlive backward().
  Var pair_mlp(Var x, const std::vector<std::array<int32_t, 2>>& pairs, Var w1, Var b1, Var w2, Var b2) {
    return record(
        [&](Matrix<T>& o) { models::pair_mlp_forward(o, value(x), pairs, weights(w1, b1, w2, b2), pair_tiles_); },
        {x, w1, b1, w2, b2},
        [this, x, &pairs, w1, b1, w2, b2](Var out) {
          pair_mlp_backward<T>({need(x), need(w1), need(b1), need(w2), need(b2)}, grad_ref(out), value(x), pairs,
                               weights(w1, b1, w2, b2), pair_grads_);
        });
  }
  // The support head as one op (models/support_head.h); `targets` and `candidates` must
  // outlive backward(). In training the candidates' mask is drawn first, then the targets'.
  Var support_head(Var h_t, Var h_c, const std::vector<int32_t>& targets, const std::vector<int32_t>& candidates,
                   const models::SupportHeadVars<Var>& w, float p) {
    if (supports_used_ == supports_.size()) supports_.emplace_back();
    const size_t k = supports_used_++;
    const bool drop = training_ && p > 0.0f;
    const auto elements = targets.size() * static_cast<size_t>(value(h_c).cols());
    const size_t mc = drop ? new_mask(elements, p) : 0, mt = drop ? new_mask(elements, p) : 0;
    const models::SupportDropout<T> masks{drop ? masks_[mt].data() : nullptr, drop ? masks_[mc].data() : nullptr,
                                          drop ? keep_scale(p) : T(1)};
    SupportHeadState<T>& st = supports_[k];
    st.targets = PairIndex::build(static_cast<int32_t>(value(h_t).rows()), targets);
    st.candidates = PairIndex::build(static_cast<int32_t>(value(h_c).rows()), candidates);
    return record(
        [&](Matrix<T>& o) {
          models::support_head_forward<T>(o, &supports_[k].acts, value(h_t), value(h_c), targets, candidates,
                                          weights(w), drop ? &masks : nullptr, support_tiles_);
        },
        {h_t, h_c, w.w1, w.b1, w.w2, w.holder},
        [this, k, h_t, h_c, &targets, w, masks, drop](Var out) {
          support_head_backward<T>({need(h_t), need(h_c), need(w.w1), need(w.b1), need(w.w2), need(w.holder)},
                                   supports_[k], grad_ref(out), value(h_t), targets, weights(w),
                                   drop ? &masks : nullptr, support_tiles_);
        });
  }
  Var row_sum(Var x) {
    return record([&](Matrix<T>& o) { models::row_sum_forward(o, value(x)); }, {x},
                  [this, x](Var out) { row_sum_backward(grad_ref(x), grad_ref(out)); });
  }
  Var hadamard(Var a, Var b) {
    return record([&](Matrix<T>& o) { models::hadamard_forward(o, value(a), value(b)); }, {a, b},
                  [this, a, b](Var out) {
                    Into into_a = Into::kAdd, into_b = Into::kAdd;
                    Matrix<T>* d_a = need_into(a, into_a);  // before b's: when a is b, b's adds to a's
                    Matrix<T>* d_b = need_into(b, into_b);
                    hadamard_backward(d_a, d_b, grad_ref(out), value(a), value(b), into_a, into_b);
                  });
  }
  Var add(Var a, Var b) {
    return record([&](Matrix<T>& o) { models::add_forward(o, value(a), value(b)); }, {a, b},
                  [this, a, b](Var out) { add_backward(need(a), need(b), grad_ref(out)); });
  }
  Var scale(Var x, float s) {
    return record([&](Matrix<T>& o) { models::scale_forward(o, value(x), static_cast<T>(s)); }, {x},
                  [this, x, s](Var out) { grad_ref(x) += static_cast<T>(s) * grad_ref(out); });
  }
  // `t` must outlive backward().
  Var listwise_cross_entropy(Var z, const models::ListwiseTargets& t) {
    return record(
        [&](Matrix<T>& o) { models::listwise_cross_entropy_forward(o, value(z), t); }, {z},
        [this, z, &t](Var out) { listwise_cross_entropy_backward(grad_ref(z), value(z), t, grad_ref(out)(0, 0)); });
  }
  Var softmax_cross_entropy(Var z, const std::vector<int32_t>& y) {
    return record(
        [&](Matrix<T>& o) { models::softmax_cross_entropy_forward(o, value(z), y); }, {z},
        [this, z, &y](Var out) { softmax_cross_entropy_backward(grad_ref(z), value(z), y, grad_ref(out)(0, 0)); });
  }
  // bce_with_logits(pair_mlp(x, pairs, w1, b1, w2, b2), y) in one pass (link_loss.h: the same
  // values, one product less). `pairs` and `y` must outlive backward().
  Var pair_mlp_bce(Var x, const std::vector<std::array<int32_t, 2>>& pairs, Var w1, Var b1, Var w2, Var b2,
                   const std::vector<float>& y) {
    if (link_losses_used_ == link_losses_.size()) link_losses_.emplace_back();
    const size_t k = link_losses_used_++;
    return record(
        [&](Matrix<T>& o) {
          o.resize(1, 1);
          o(0, 0) = pair_mlp_bce_forward(link_losses_[k], value(x), pairs, weights(w1, b1, w2, b2), y);
        },
        {x, w1, b1, w2, b2},
        [this, k, x, &pairs, w1, b1, w2, b2, &y](Var out) {
          pair_mlp_bce_backward<T>({need(x), need(w1), need(b1), need(w2), need(b2)}, link_losses_[k], value(x), pairs,
                                   weights(w1, b1, w2, b2), y, grad_ref(out)(0, 0));
        });
  }
  Var bce_with_logits(Var z, const std::vector<float>& y) {
    return record([&](Matrix<T>& o) { models::bce_with_logits_forward(o, value(z), y); }, {z},
                  [this, z, &y](Var out) { bce_with_logits_backward(grad_ref(z), value(z), y, grad_ref(out)(0, 0)); });
  }

 private:
  struct Node {
    Matrix<T> value, grad;
    bool requires_grad = false;
    uint64_t grad_generation = 0;  // grad holds this generation's gradient when equal
  };
  struct Step {
    Var output;
    std::function<void()> fn;
  };

  // A dropout mask of n elements drawn from rng_ (its slot in masks_): that of
  // rng_.uniform_float() >= p, compared as integers: uniform_float() is (next() >> 40) * 2^-24
  // exactly, so it is >= p exactly when next() >> 40 >= ceil(p * 2^24). The same draws, the
  // same weights, a third of the time. Written in place: the same shape every epoch keeps the
  // buffer (no allocation, no page faults).
  size_t new_mask(size_t n, float p) {
    if (masks_used_ == masks_.size()) masks_.emplace_back();
    const size_t m = masks_used_++;
    masks_[m].resize(n);
    draw_mask(masks_[m].data(), n, static_cast<uint64_t>(std::ceil(static_cast<double>(p) * 0x1.0p24)));
    return m;
  }
  static T keep_scale(float p) { return static_cast<T>(1.0 / (1.0 - p)); }

  // mask[i] = 1 when draw i of rng_ passes the threshold, else 0, for i in [0, n). A large
  // mask is drawn in pieces, kStreams on each OpenMP thread drawn side by side in vector lanes
  // (common/rng_lanes.h): piece j starts from the state j * len draws on (RngJump, made once per
  // size), and the last piece runs to n and leaves rng_ where n draws would. So it is the serial
  // stream, the same mask and the same weights for any thread count; drawn one at a time, the
  // support head's 3.2 M draws an epoch were a third of thor101's training time, and two
  // interleaved scalar streams a thread still 9%.
  static constexpr size_t kParallelDraws = size_t{1} << 16;
  static constexpr size_t kStreams = kRngLanes;
  void draw_mask(uint8_t* mask, size_t n, uint64_t threshold) {
    const int threads = std::max(1, omp_get_max_threads());
    const size_t pieces = static_cast<size_t>(threads) * kStreams, len = n / pieces;
    if (n < kParallelDraws) {
      for (size_t i = 0; i < n; ++i) mask[i] = (rng_.next() >> 40) >= threshold;
      return;
    }
    const std::vector<RngJump>& jumps = jumps_for(len, pieces);
    Rng end = rng_;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int k = 0; k < threads; ++k) {
      std::array<Rng, kStreams> r{rng_, rng_, rng_, rng_, rng_, rng_, rng_, rng_};
      std::array<uint8_t*, kStreams> out{};
      for (size_t s = 0; s < kStreams; ++s) {
        const size_t j = static_cast<size_t>(k) * kStreams + s;
        if (j > 0) r[s] = jumps[j - 1].apply(rng_);
        out[s] = mask + j * len;
      }
      draw_threshold_lanes(r, out, len, threshold);
      if (k == threads - 1) {  // the last piece runs to n
        Rng& last = r[kStreams - 1];
        for (size_t i = pieces * len; i < n; ++i) mask[i] = (last.next() >> 40) >= threshold;
        end = last;
      }
    }
    rng_ = end;
  }
  // The jumps to the starts of pieces 1 .. pieces - 1 of len draws each.
  const std::vector<RngJump>& jumps_for(size_t len, size_t pieces) {
    std::vector<RngJump>& jumps = jumps_[{len, pieces}];
    while (jumps.size() + 1 < pieces) jumps.emplace_back(len * (jumps.size() + 1));
    return jumps;
  }

  // The next node slot. Slots (and their matrices) survive reset(), so a training loop that
  // builds the same graph every epoch writes into the same memory instead of allocating
  // hundreds of megabytes of fresh pages each time.
  Var next_slot(bool requires_grad) {
    if (used_ == nodes_.size()) nodes_.emplace_back();
    nodes_[used_].requires_grad = requires_grad;
    return static_cast<Var>(used_++);
  }
  Var push(Matrix<T> value, bool requires_grad) {
    const Var v = next_slot(requires_grad);
    nodes_[static_cast<size_t>(v)].value = std::move(value);
    return v;
  }
  template <class Fwd, class F>
  Var record(Fwd&& forward, std::initializer_list<Var> inputs, F&& backward) {
    bool any = false;
    for (Var v : inputs) any = any || requires_grad(v);
    const Var out = next_slot(any);
    forward(nodes_[static_cast<size_t>(out)].value);
    if (any) backward_.push_back(Step{out, [f = std::forward<F>(backward), out] { f(out); }});
    return out;
  }
  // The gradient buffer of v, zero-filled in v's shape on first use in this generation.
  Matrix<T>& grad_ref(Var v) {
    Node& n = nodes_[static_cast<size_t>(v)];
    if (n.grad_generation != generation_ || n.grad.rows() != n.value.rows() || n.grad.cols() != n.value.cols()) {
      n.grad.resize(n.value.rows(), n.value.cols());
      models::for_element_ranges(n.grad.size(), [&](Eigen::Index b, Eigen::Index k) {
        std::fill(n.grad.data() + b, n.grad.data() + b + k, T(0));  // by the threads: 1.6 M floats
      });
      n.grad_generation = generation_;
    }
    return n.grad;
  }
  Matrix<T>* need(Var v) { return requires_grad(v) ? &grad_ref(v) : nullptr; }
  // For an op that writes every element of v's gradient: its buffer in v's shape and, when
  // nothing has written to it in this pass, `into` = kStore and the memory as it was, not
  // zeroed (the op stores where it would add). Null when v needs no gradient.
  Matrix<T>* need_into(Var v, Into& into) {
    into = Into::kAdd;
    if (!requires_grad(v)) return nullptr;
    Node& n = nodes_[static_cast<size_t>(v)];
    if (n.grad_generation == generation_ && n.grad.rows() == n.value.rows() && n.grad.cols() == n.value.cols())
      return &n.grad;
    n.grad.resize(n.value.rows(), n.value.cols());
    n.grad_generation = generation_;
    into = Into::kStore;
    return &n.grad;
  }
  models::PairMlpWeights<T> weights(Var w1, Var b1, Var w2, Var b2) const {
    return {value(w1), value(b1), value(w2), value(b2)};
  }
  models::SupportHeadWeights<T> weights(const models::SupportHeadVars<Var>& w) const {
    return {value(w.w1), value(w.b1), value(w.w2), value(w.holder)};
  }

  size_t used_ = 0, masks_used_ = 0, link_losses_used_ = 0, supports_used_ = 0;
  uint64_t generation_ = 1;
  bool training_;
  Rng rng_;
  std::vector<Node> nodes_;
  std::vector<Step> backward_;
  std::vector<models::PairTile<T>> pair_tiles_;  // pair_mlp's, one a thread
  std::vector<PairTileGrads<T>> pair_grads_;
  std::vector<FusedLinkLoss<T>> link_losses_;                        // pair_mlp_bce's, one a use in the pass
  std::vector<SupportHeadState<T>> supports_;                        // support_head's, one a use in the pass
  std::vector<models::SupportTile<T>> support_tiles_;                // support_head's, one a thread
  std::vector<std::vector<uint8_t>> masks_;                          // 1: kept
  std::map<std::pair<size_t, size_t>, std::vector<RngJump>> jumps_;  // per (piece length, pieces)
  std::unordered_map<std::string, Var> params_;
};

}  // namespace gnnav::train
