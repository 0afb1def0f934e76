#pragma once
// The goal parser's model: an instruction ("Cut the bread with the knife.") to a goal in the
// Symbolic Goal Learning form (action, object, subject), e.g. (cut, bread, knife). Written once,
// as a template over an execution context like the GAT (gat_model.h): train/ trains it on the
// tape, the runtime runs it with PlainContext.
//
//   tokens     lower-case words (tokenize()), each a GloVe row; one extra zero row per sentence
//              stands for the sentence itself
//   context    h_i = ELU([x_{i-1}, x_i, x_{i+1}] W_c + b_c)       [N, hidden]: a word and its
//              neighbours, so "in the plate" reads differently from "the plate and"
//   pooling    one attention head per slot, GATConv-style, from every word to its sentence:
//              alpha_i = softmax_i(LeakyReLU(a_src . z_i + a_dst . z_s)), p_s = sum_i alpha_i z_i,
//              z = h W_p                                            [B, 3 F]
//   slots      logits_k = p_s W_k + b_k, one classifier per slot (action, object, subject);
//              "unknown" is a class of the object and subject slots
#include <array>
#include <map>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/models/gat_model.h"
#include "gnnav/models/message_graph.h"
#include "gnnav/models/parameters.h"

namespace gnnav::models {

inline constexpr int kGoalSlots = 3;
const std::array<const char*, kGoalSlots>& goal_slot_names();  // "action", "object", "subject"

struct GoalModelConfig {
  int token_dim = 100;     // GloVe width
  int hidden = 64;         // the context layer
  int slot_features = 32;  // F, per slot's attention head
  std::array<std::vector<std::string>, kGoalSlots> classes;  // per slot, the class names
  std::string to_json() const;
  static GoalModelConfig from_json(std::string_view json, const std::string& name);  // throws gnnav::Error
  void validate() const;
};

// The layout, in this order: ctx.weight [3 D, hidden], ctx.bias [1, hidden], pool.lin
// [hidden, 3 F], pool.att_src and pool.att_dst [3, F], then per slot head.<slot>.weight
// [3 F, classes] and head.<slot>.bias [1, classes].
ParameterLayout goal_layout(const GoalModelConfig& config);

struct GoalParameters {
  GoalModelConfig config;
  ParameterLayout layout;
  std::vector<float> values;
  explicit GoalParameters(const GoalModelConfig& c) : config(c), layout(goal_layout(c)), values(layout.total(), 0.0f) {}
  MatrixMap<float> tensor(const std::string& n) {
    const TensorSpec& s = layout.at(n);
    return {values.data() + s.offset, s.rows, s.cols};
  }
  ConstMatrixMap<float> tensor(const std::string& n) const {
    const TensorSpec& s = layout.at(n);
    return {values.data() + s.offset, s.rows, s.cols};
  }
};

// Lower-case ASCII words and numbers; everything else separates ("I'd like" -> i, d, like).
std::vector<std::string> tokenize(std::string_view text);

// A batch of sentences laid out for the model: rows are every sentence's tokens, then one row
// per sentence; prev/next give each row's neighbour (a sentence's own row at its ends), and the
// graph joins every token to its sentence row.
struct GoalBatch {
  Matrix<float> x;  // [N, token_dim]
  std::vector<int32_t> prev, next, sentence_rows;
  MessageGraph graph;
  // Builds the batch from each sentence's token vectors ([tokens, token_dim] each).
  static GoalBatch from_sentences(const std::vector<Matrix<float>>& sentences, int token_dim);
};

template <class Var>
struct GoalParamVars {
  Var ctx_w{}, ctx_b{}, pool{}, att_src{}, att_dst{};
  std::array<Var, kGoalSlots> head_w{}, head_b{};
};

template <class Ctx>
GoalParamVars<typename Ctx::Var> bind_goal_parameters(Ctx& ctx, const GoalParameters& p) {
  GoalParamVars<typename Ctx::Var> v;
  auto get = [&](const std::string& n) { return ctx.parameter(n, p.tensor(n)); };
  v.ctx_w = get("ctx.weight");
  v.ctx_b = get("ctx.bias");
  v.pool = get("pool.lin");
  v.att_src = get("pool.att_src");
  v.att_dst = get("pool.att_dst");
  for (int k = 0; k < kGoalSlots; ++k) {
    v.head_w[static_cast<size_t>(k)] = get(std::string("head.") + goal_slot_names()[static_cast<size_t>(k)] + ".weight");
    v.head_b[static_cast<size_t>(k)] = get(std::string("head.") + goal_slot_names()[static_cast<size_t>(k)] + ".bias");
  }
  return v;
}

// Per slot, logits [B, classes] of every sentence of the batch.
template <class Ctx>
std::array<typename Ctx::Var, kGoalSlots> goal_logits(Ctx& ctx, const GoalParamVars<typename Ctx::Var>& p, typename Ctx::Var x,
                                                      const GoalBatch& b) {
  auto c = ctx.concat_columns(ctx.concat_columns(ctx.gather_rows(x, b.prev), x), ctx.gather_rows(x, b.next));
  auto h = ctx.elu(ctx.bias_add(ctx.linear(c, p.ctx_w), p.ctx_b));
  auto z = ctx.linear(h, p.pool);
  auto e = ctx.leaky_relu(ctx.edge_scores(ctx.attention_scores(z, p.att_src), ctx.attention_scores(z, p.att_dst), b.graph), 0.2f);
  auto pooled = ctx.gather_rows(ctx.aggregate(ctx.edge_softmax(e, b.graph, 0), z, b.graph), b.sentence_rows);
  std::array<typename Ctx::Var, kGoalSlots> out;
  for (size_t k = 0; k < kGoalSlots; ++k) out[k] = ctx.bias_add(ctx.linear(pooled, p.head_w[k]), p.head_b[k]);
  return out;
}

// The goal parser as one safetensors file: the parameters, the token table (the words seen in
// training and the class names, with their GloVe rows, "token_vectors" [V, token_dim]) and
// metadata: gnnav_kind "goal_parser", gnnav_format_version, gnnav_goal_config, gnnav_tokens
// (JSON array) and gnnav_checksum (FNV-1a 64 of the tensor data).
struct GoalModelFile {
  explicit GoalModelFile(const GoalModelConfig& c) : params(c) {}
  GoalParameters params;
  std::vector<std::string> tokens;
  Matrix<float> token_vectors;
  std::map<std::string, std::string> metadata;  // extra keys (training summary)
};
std::string serialize_goal_model(const GoalModelFile& m);
GoalModelFile parse_goal_model(std::string_view bytes, const std::string& name);  // validates everything; throws gnnav::Error

}  // namespace gnnav::models
