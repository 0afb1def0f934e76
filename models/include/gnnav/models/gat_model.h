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

namespace gnnav::models {

// The model's parameters as variables of a context, by role.
template <class Var>
struct ParameterVars {
  Var embedding{};  // only with learned features
  std::vector<Var> lin, att_src, att_dst, bias;
  Var fc1_w{}, fc1_b{}, fc2_w{}, fc2_b{};
};

template <class Ctx>
ParameterVars<typename Ctx::Var> bind_parameters(Ctx& ctx, const ModelParameters& p) {
  ParameterVars<typename Ctx::Var> v;
  auto get = [&](const std::string& name) { return ctx.parameter(name, p.tensor(name)); };
  if (p.config.uses_learned()) v.embedding = get("embedding");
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

// H[N, out] = GAT encoder of X[N, in] over g. Per layer: dropout(x) -> x W -> attention scores
// of sources and destinations -> per-edge sum -> LeakyReLU -> edge softmax -> dropout ->
// aggregate -> head mean (if not concatenated) -> bias -> ELU (if set).
template <class Ctx>
typename Ctx::Var encode(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                         typename Ctx::Var x, const MessageGraph& g) {
  auto h = x;
  for (size_t l = 0; l < c.layers.size(); ++l) {
    const GatLayerConfig& layer = c.layers[l];
    auto in = ctx.dropout(h, c.feature_dropout);
    auto z = ctx.linear(in, p.lin[l]);
    auto s_src = ctx.attention_scores(z, p.att_src[l]);
    auto s_dst = ctx.attention_scores(z, p.att_dst[l]);
    auto e = ctx.leaky_relu(ctx.edge_scores(s_src, s_dst, g), c.negative_slope);
    auto alpha = ctx.dropout(ctx.edge_softmax(e, g, static_cast<int>(l)), c.attention_dropout);
    auto out = ctx.aggregate(alpha, z, g);
    if (!layer.concat && layer.heads > 1) out = ctx.head_mean(out, layer.heads);
    out = ctx.bias_add(out, p.bias[l]);
    h = layer.elu ? ctx.elu(out) : out;
  }
  return h;
}

// logits[B, 1] of the link between each pair: MLP(h_u (*) h_v) or sum(h_u (*) h_v).
template <class Ctx>
typename Ctx::Var score_pairs(Ctx& ctx, const ModelConfig& c, const ParameterVars<typename Ctx::Var>& p,
                              typename Ctx::Var h, const std::vector<std::array<int32_t, 2>>& pairs) {
  auto z = ctx.gather_hadamard(h, pairs);
  if (c.predictor == ModelConfig::Predictor::kDot) return ctx.row_sum(z);
  auto hidden = ctx.relu(ctx.bias_add(ctx.linear(z, p.fc1_w), p.fc1_b));
  return ctx.bias_add(ctx.linear(hidden, p.fc2_w), p.fc2_b);
}

// Runs the forward functions and nothing else (inference: dropout is the identity). Keeps the
// attention coefficients of the last call per layer when asked, for explanations.
template <class T>
class PlainContext {
 public:
  using Var = Matrix<T>;
  bool keep_attention = false;
  std::vector<Matrix<T>> attention;  // per layer, [E, H], when keep_attention

  Var parameter(const std::string&, const ConstMatrixMap<float>& value) { return value.template cast<T>(); }
  Var linear(const Var& x, const Var& w) { Var o; linear_forward(o, x, w); return o; }
  Var bias_add(const Var& x, const Var& b) { Var o; bias_add_forward(o, x, b); return o; }
  Var attention_scores(const Var& h, const Var& a) { Var o; attention_scores_forward(o, h, a); return o; }
  Var edge_scores(const Var& s, const Var& d, const MessageGraph& g) { Var o; edge_scores_forward(o, s, d, g); return o; }
  Var leaky_relu(const Var& x, float slope) { Var o; leaky_relu_forward(o, x, static_cast<T>(slope)); return o; }
  Var edge_softmax(const Var& e, const MessageGraph& g, int layer) {
    Var o;
    edge_softmax_forward(o, e, g);
    if (keep_attention) {
      if (attention.size() <= static_cast<size_t>(layer)) attention.resize(static_cast<size_t>(layer) + 1);
      attention[static_cast<size_t>(layer)] = o;
    }
    return o;
  }
  Var dropout(const Var& x, float) { return x; }
  Var aggregate(const Var& a, const Var& x, const MessageGraph& g) { Var o; aggregate_forward(o, a, x, g); return o; }
  Var head_mean(const Var& x, int heads) { Var o; head_mean_forward(o, x, heads); return o; }
  Var elu(const Var& x) { Var o; elu_forward(o, x); return o; }
  Var relu(const Var& x) { Var o; relu_forward(o, x); return o; }
  Var concat_columns(const Var& a, const Var& b) { Var o; concat_columns_forward(o, a, b); return o; }
  Var gather_hadamard(const Var& h, const std::vector<std::array<int32_t, 2>>& pairs) {
    Var o;
    gather_hadamard_forward(o, h, pairs);
    return o;
  }
  Var row_sum(const Var& x) { Var o; row_sum_forward(o, x); return o; }
};

}  // namespace gnnav::models
