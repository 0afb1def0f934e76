#pragma once
// The model, written once. encode() and score_pairs() are templates over an execution context
// `Ctx`, which supplies the operations (linear, attention_scores, edge_softmax, ...) on its own
// variable type `Ctx::Var`:
//   - models::PlainContext<T> (below) just runs the forward functions of ops.h: the runtime and
//     evaluation use it;
//   - train::Tape<T> runs the same forward functions and records their backward halves.
// So the architecture that is trained is, by construction, the one the robot runs.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gnnav/models/message_graph.h"
#include "gnnav/models/model_config.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/parameters.h"
#include "gnnav/models/support_head.h"

namespace gnnav::models {

// The model's parameters as variables of a context, by role.
template <class Var>
struct ParameterVars {
  Var embedding{};  // only with learned features
  std::vector<Var> lin, att_src, att_dst, bias;
  Var fc1_w{}, fc1_b{}, fc2_w{}, fc2_b{};
  Var support_fc1_w{}, support_fc1_b{}, support_fc2_w{}, support_holder{};  // support head only
};

// `embedding` false leaves the learned embedding unbound: a context that only runs passes from
// first-layer projections (encode_projected) never reads it, and it is the largest tensor.
template <class Ctx>
ParameterVars<typename Ctx::Var> bind_parameters(Ctx& ctx, const ModelParameters& p, bool embedding = true) {
  ParameterVars<typename Ctx::Var> v;
  auto get = [&](const std::string& name) { return ctx.parameter(name, p.tensor(name)); };
  if (embedding && p.config.uses_learned()) v.embedding = get("embedding");
  for (size_t l = 0; l < p.config.layers.size(); ++l) {
    const std::string pre = "gat." + std::to_string(l) + ".";
    v.lin.push_back(get(pre + "lin.weight"));
    v.att_src.push_back(get(pre + "att_src"));
    v.att_dst.push_back(get(pre + "att_dst"));
    v.bias.push_back(get(pre + "bias"));
  }
  if (p.config.predictor == ModelConfig::Predictor::kMlp) {
    v.fc1_w = get("predictor.fc1.weight");
    v.fc1_b = get("predictor.fc1.bias");
    v.fc2_w = get("predictor.fc2.weight");
    v.fc2_b = get("predictor.fc2.bias");
  }
  if (p.config.has_support_head()) {
    v.support_fc1_w = get("support.fc1.weight");
    v.support_fc1_b = get("support.fc1.bias");
    v.support_fc2_w = get("support.fc2.weight");
    v.support_holder = get("support.holder.weight");
  }
  return v;
}

// The node features fed to the first layer: GloVe rows, the learned embedding, or both.
template <class Ctx>
typename Ctx::Var node_features(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                                typename Ctx::Var glove) {
  switch (c.features) {
    case ModelConfig::Features::kGlove: return glove;
    case ModelConfig::Features::kLearned: return p.embedding;
    case ModelConfig::Features::kGloveAndLearned: return ctx.concat_columns(glove, p.embedding);
  }
  return glove;
}

// One GAT layer from its projection z = dropout(h) W_l onward: attention scores of sources
// and destinations -> per-edge sum -> LeakyReLU -> edge softmax -> dropout -> aggregate ->
// head mean (if not concatenated) -> bias -> ELU (if set).
template <class Ctx>
typename Ctx::Var gat_layer(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p, size_t l,
                            typename Ctx::Var z, const MessageGraph& g) {
  const GatLayerConfig& layer = c.layers[l];
  auto s_src = ctx.attention_scores(z, p.att_src[l]);
  auto s_dst = ctx.attention_scores(z, p.att_dst[l]);
  auto e = ctx.leaky_relu(ctx.edge_scores(s_src, s_dst, g), c.negative_slope);
  auto alpha = ctx.dropout(ctx.edge_softmax(e, g, static_cast<int>(l)), c.attention_dropout);
  auto out = ctx.aggregate(alpha, z, g);
  if (!layer.concat && layer.heads > 1) out = ctx.head_mean(out, layer.heads);
  out = ctx.bias_add(out, p.bias[l]);
  return layer.elu ? ctx.elu(out) : out;
}

// H[N, out] = GAT encoder of X[N, in] over g: per layer, dropout(h) -> h W -> gat_layer.
template <class Ctx>
typename Ctx::Var encode(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p, typename Ctx::Var x,
                         const MessageGraph& g) {
  auto h = x;
  for (size_t l = 0; l < c.layers.size(); ++l)
    h = gat_layer(ctx, c, p, l, ctx.linear(ctx.dropout(h, c.feature_dropout), p.lin[l]), g);
  return h;
}

// The same encoder given the first layer's projection Z0[N, H*F] = X W_0 instead of X. At
// inference (no dropout) a node's row of Z0 depends only on its category, so the runtime
// projects every category once and gathers rows per query instead of multiplying again.
// `last`, when given, is the last layer's graph: g restricted to the incoming edges of the
// nodes whose embeddings will be read. Their rows are exact; other rows are the bias only.
template <class Ctx>
typename Ctx::Var encode_projected(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                                   typename Ctx::Var z0, const MessageGraph& g, const MessageGraph* last = nullptr) {
  const size_t layers = c.layers.size();
  auto graph = [&](size_t l) -> const MessageGraph& { return l + 1 == layers && last ? *last : g; };
  auto h = gat_layer(ctx, c, p, 0, z0, graph(0));
  for (size_t l = 1; l < layers; ++l) h = gat_layer(ctx, c, p, l, ctx.linear(h, p.lin[l]), graph(l));
  return h;
}

// logits[B, 1] of the link between each pair: MLP(h_u (*) h_v) or sum(h_u (*) h_v). From
// kTiledPairs pairs on, the MLP runs as one op in cache-sized tiles (ops.h, pair_mlp_forward).
template <class Ctx>
typename Ctx::Var score_pairs(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                              typename Ctx::Var h, const std::vector<std::array<int32_t, 2>>& pairs) {
  if (c.predictor == ModelConfig::Predictor::kMlp && pairs.size() >= kTiledPairs)
    return ctx.pair_mlp(h, pairs, p.fc1_w, p.fc1_b, p.fc2_w, p.fc2_b);
  auto z = ctx.gather_hadamard(h, pairs);
  if (c.predictor == ModelConfig::Predictor::kDot) return ctx.row_sum(z);
  auto hidden = ctx.relu(ctx.bias_add(ctx.linear(z, p.fc1_w), p.fc1_b));
  return ctx.bias_add(ctx.linear(hidden, p.fc2_w), p.fc2_b);
}

// The graded support head: s[B, 1] for pairs[b] = (target t, candidate f),
//   s(t, f) = w2 . ReLU(W1^T (h_t (*) h_f) + b1) + w_holder . h_f
// The first term is how well the two go together; the second how much anything rests on, in or
// at f, whatever the target (big support surfaces), which the data shows for every target. Only
// differences between one target's candidates mean anything: the scores are a softmax's logits,
//   P(t at f | t at one of the candidates) = exp s(t, f) / sum_g exp s(t, g),
// trained listwise on support-relationship counts (train/trainer.h), so a constant would cancel
// and the head has no output bias. Both encodings are of categories from their own features
// alone (the encoder over no edges, self loops only): where a thing rests is a property of the
// two categories, and the messages a category gets from Visual Genome's whole neighbourhood in
// training are not those it gets from the few objects near it in a room. `h_targets` and
// `h_candidates` may be the same encoding.
template <class Ctx>
typename Ctx::Var score_support(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                                typename Ctx::Var h_targets, typename Ctx::Var h_candidates,
                                const std::vector<int32_t>& targets, const std::vector<int32_t>& candidates) {
  // One op in cache-sized tiles (support_head.h): gather both sides, dropout in training (the
  // candidates' mask drawn first), z = h_t (*) h_f, ReLU(z W1 + b1) w2 + h_f w_holder.
  return ctx.support_head(h_targets, h_candidates, targets, candidates,
                          {p.support_fc1_w, p.support_fc1_b, p.support_fc2_w, p.support_holder}, c.support_dropout);
}

// Runs the forward functions and nothing else (inference: dropout is the identity). Results
// live in numbered slots whose matrices survive rewind(): a caller that runs the same shapes
// again (the runtime pads its graphs to a fixed capacity) writes into the same memory and
// allocates nothing. The attention coefficients of the last pass are kept per layer, for
// explanations.
template <class T>
class PlainContext {
 public:
  using Var = int;

  const Matrix<T>& value(Var v) const { return slots_[static_cast<size_t>(v)]; }
  // A writable slot of the given shape (its old contents when the shape repeats).
  Var scratch(Eigen::Index rows, Eigen::Index cols) {
    const Var v = next();
    slots_[static_cast<size_t>(v)].resize(rows, cols);
    return v;
  }
  Matrix<T>& mutable_value(Var v) { return slots_[static_cast<size_t>(v)]; }
  Var constant(const Matrix<T>& value) {
    const Var v = next();
    slots_[static_cast<size_t>(v)] = value;
    return v;
  }
  // The slot count now: rewind(mark()) later forgets everything made after this point (the
  // bound parameters stay) but keeps the memory.
  size_t mark() const { return used_; }
  void rewind(size_t mark) { used_ = mark; }
  // Per layer, the slot of the attention coefficients [E, H] of the last pass.
  Var attention(size_t layer) const { return attention_.at(layer); }

  Var parameter(const std::string&, const ConstMatrixMap<float>& value) {
    const Var v = next();
    slots_[static_cast<size_t>(v)] = value.template cast<T>();
    return v;
  }
  Var linear(Var x, Var w) {
    return run([&](Matrix<T>& o) { linear_forward(o, value(x), value(w)); });
  }
  Var bias_add(Var x, Var b) {
    return run([&](Matrix<T>& o) { bias_add_forward(o, value(x), value(b)); });
  }
  Var attention_scores(Var h, Var a) {
    return run([&](Matrix<T>& o) { attention_scores_forward(o, value(h), value(a)); });
  }
  Var edge_scores(Var s, Var d, const MessageGraph& g) {
    return run([&](Matrix<T>& o) { edge_scores_forward(o, value(s), value(d), g); });
  }
  Var leaky_relu(Var x, float slope) {
    return run([&](Matrix<T>& o) { leaky_relu_forward(o, value(x), static_cast<T>(slope)); });
  }
  Var edge_softmax(Var e, const MessageGraph& g, int layer) {
    const Var v = run([&](Matrix<T>& o) { edge_softmax_forward(o, value(e), g); });
    if (attention_.size() <= static_cast<size_t>(layer)) attention_.resize(static_cast<size_t>(layer) + 1, -1);
    attention_[static_cast<size_t>(layer)] = v;
    return v;
  }
  Var dropout(Var x, float) { return x; }
  Var aggregate(Var a, Var x, const MessageGraph& g) {
    return run([&](Matrix<T>& o) { aggregate_forward(o, value(a), value(x), g); });
  }
  Var head_mean(Var x, int heads) {
    return run([&](Matrix<T>& o) { head_mean_forward(o, value(x), heads); });
  }
  Var elu(Var x) {
    return run([&](Matrix<T>& o) { elu_forward(o, value(x)); });
  }
  Var relu(Var x) {
    return run([&](Matrix<T>& o) { relu_forward(o, value(x)); });
  }
  Var concat_columns(Var a, Var b) {
    return run([&](Matrix<T>& o) { concat_columns_forward(o, value(a), value(b)); });
  }
  Var gather_hadamard(Var h, const std::vector<std::array<int32_t, 2>>& pairs) {
    return run([&](Matrix<T>& o) { gather_hadamard_forward(o, value(h), pairs); });
  }
  Var pair_mlp(Var x, const std::vector<std::array<int32_t, 2>>& pairs, Var w1, Var b1, Var w2, Var b2) {
    return run([&](Matrix<T>& o) {
      pair_mlp_forward(o, value(x), pairs, {value(w1), value(b1), value(w2), value(b2)}, pair_tiles_);
    });
  }
  Var row_sum(Var x) {
    return run([&](Matrix<T>& o) { row_sum_forward(o, value(x)); });
  }
  Var hadamard(Var a, Var b) {
    return run([&](Matrix<T>& o) { hadamard_forward(o, value(a), value(b)); });
  }
  Var add(Var a, Var b) {
    return run([&](Matrix<T>& o) { add_forward(o, value(a), value(b)); });
  }
  Var gather_rows(Var x, const std::vector<int32_t>& idx) {
    return run([&](Matrix<T>& o) { gather_rows_forward(o, value(x), idx); });
  }
  Var support_head(Var h_targets, Var h_candidates, const std::vector<int32_t>& targets,
                   const std::vector<int32_t>& candidates, const SupportHeadVars<Var>& w, float) {
    return run([&](Matrix<T>& o) {
      support_head_forward<T>(o, nullptr, value(h_targets), value(h_candidates), targets, candidates,
                              {value(w.w1), value(w.b1), value(w.w2), value(w.holder)}, nullptr, support_tiles_);
    });
  }

 private:
  // The output slot is taken before the inputs are read: growing the slot vector moves the
  // matrices, and a reference taken earlier would dangle.
  Var next() {
    if (used_ == slots_.size()) slots_.emplace_back();
    return static_cast<Var>(used_++);
  }
  template <class Fwd>
  Var run(Fwd&& forward) {
    const Var out = next();
    forward(slots_[static_cast<size_t>(out)]);
    return out;
  }
  size_t used_ = 0;
  std::vector<Matrix<T>> slots_;
  std::vector<Var> attention_;
  std::vector<PairTile<T>> pair_tiles_;        // pair_mlp's, one a thread
  std::vector<SupportTile<T>> support_tiles_;  // support_head's, one a thread
};

}  // namespace gnnav::models
