#pragma once
// The goal parser's model: an instruction ("Cut me some bread, please.") to a goal in the
// Symbolic Goal Learning form (action, object, subject), e.g. (cut, bread, knife). It classifies
// the task from the whole sentence and fills the object and subject slots by POINTING at the
// word that names each, so a noun never seen in training still lands in its slot; the pointed
// word becomes an AI2-THOR type through GoalVocabulary (goal_vocabulary.h). Written once, as a
// template over an execution context like the GAT (gat_model.h): train/ trains it on the tape,
// the runtime runs it with PlainContext.
//
//   tokens   lower-case words (tokenize()), each a GloVe row; one extra zero row per sentence
//            stands for the sentence itself (and for "no word names this slot")
//   context  h1 = ELU([x_{i-1}, x_i, x_{i+1}] W_1 + b_1)                  [N, hidden]
//            h  = h1 + ELU([h1_{i-1}, h1_i, h1_{i+1}] W_2 + b_2)          a window of five words
//   pooling  one attention head per slot, GATConv-style, from every word to its sentence:
//            alpha_i = softmax_i(LeakyReLU(a_src . z_i + a_dst . z_s)), p_s = sum_i alpha_i z_i,
//            z = h W_p                                                     [B, 3 F]
//   task     logits = p_s W_t + b_t over clean, cook, cut, pick_and_place, delivery
//   pointers for the object and the subject slot, over the sentence's words and its own row:
//            score_i = (h_i W_key) . (p_s W_query) + h_i . w_word         [words + 1]
//            softmax over them; the sentence's own row means no word names the slot
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/models/gat_model.h"
#include "gnnav/models/goal_vocabulary.h"
#include "gnnav/models/message_graph.h"
#include "gnnav/models/parameters.h"

namespace gnnav::models {

inline constexpr int kGoalSlots = 3;
const std::array<const char*, kGoalSlots>& goal_slot_names();  // "action", "object", "subject"
inline constexpr int kGoalPointers = 2;                        // the object and the subject slot
inline constexpr int kGoalTasks = 5;
const std::array<const char*, kGoalTasks>& goal_task_names();  // clean, cook, cut, pick_and_place, delivery

struct GoalModelConfig {
  int token_dim = 100;     // GloVe width
  int hidden = 64;         // the context layers
  int slot_features = 32;  // F, per slot's attention head
  int key_dim = 32;        // the pointers' key and query width
  std::string to_json() const;
  static GoalModelConfig from_json(std::string_view json, const std::string& name);  // throws gnnav::Error
  void validate() const;
};

// The layout, in this order: ctx1.weight [3 D, hidden], ctx1.bias [1, hidden], ctx2.weight
// [3 hidden, hidden], ctx2.bias [1, hidden], pool.lin [hidden, 3 F], pool.att_src and
// pool.att_dst [3, F], task.weight [3 F, 5], task.bias [1, 5], then per pointer (object,
// subject) ptr.<slot>.key [hidden, K], ptr.<slot>.query [3 F, K], ptr.<slot>.word [hidden, 1].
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
// per sentence; prev/next give each row's neighbour (a sentence's own row at its ends), the graph
// joins every token to its sentence row, sentence_of maps every row to its sentence's row, and
// each sentence's pointer candidates are rows pointer_rows[pointer_begin[s] ..
// pointer_begin[s + 1]): its words in order, then its own row.
struct GoalBatch {
  Matrix<float> x;  // [N, token_dim]
  std::vector<int32_t> prev, next, sentence_rows, sentence_of, pointer_rows, pointer_begin;
  MessageGraph graph;
  // Builds the batch from each sentence's token vectors ([tokens, token_dim] each).
  static GoalBatch from_sentences(const std::vector<Matrix<float>>& sentences, int token_dim);
};

template <class Var>
struct GoalParamVars {
  Var ctx1_w{}, ctx1_b{}, ctx2_w{}, ctx2_b{}, pool{}, att_src{}, att_dst{}, task_w{}, task_b{};
  std::array<Var, kGoalPointers> key{}, query{}, word{};
};

template <class Ctx>
GoalParamVars<typename Ctx::Var> bind_goal_parameters(Ctx& ctx, const GoalParameters& p) {
  GoalParamVars<typename Ctx::Var> v;
  auto get = [&](const std::string& n) { return ctx.parameter(n, p.tensor(n)); };
  v.ctx1_w = get("ctx1.weight");
  v.ctx1_b = get("ctx1.bias");
  v.ctx2_w = get("ctx2.weight");
  v.ctx2_b = get("ctx2.bias");
  v.pool = get("pool.lin");
  v.att_src = get("pool.att_src");
  v.att_dst = get("pool.att_dst");
  v.task_w = get("task.weight");
  v.task_b = get("task.bias");
  for (size_t k = 0; k < kGoalPointers; ++k) {
    const std::string slot = std::string("ptr.") + goal_slot_names()[k + 1];
    v.key[k] = get(slot + ".key");
    v.query[k] = get(slot + ".query");
    v.word[k] = get(slot + ".word");
  }
  return v;
}

template <class Var>
struct GoalOutputs {
  Var task;                                 // [B, 5]
  std::array<Var, kGoalPointers> pointers;  // [pointer_rows, 1]: each sentence's candidates' scores
};

// [x_{i-1}, x_i, x_{i+1}] for every row.
template <class Ctx>
typename Ctx::Var goal_window(Ctx& ctx, typename Ctx::Var x, const GoalBatch& b) {
  return ctx.concat_columns(ctx.concat_columns(ctx.gather_rows(x, b.prev), x), ctx.gather_rows(x, b.next));
}

template <class Ctx>
GoalOutputs<typename Ctx::Var> goal_forward(Ctx& ctx, const GoalParamVars<typename Ctx::Var>& p, typename Ctx::Var x,
                                            const GoalBatch& b) {
  auto h1 = ctx.elu(ctx.bias_add(ctx.linear(goal_window(ctx, x, b), p.ctx1_w), p.ctx1_b));
  auto h = ctx.add(h1, ctx.elu(ctx.bias_add(ctx.linear(goal_window(ctx, h1, b), p.ctx2_w), p.ctx2_b)));
  auto z = ctx.linear(h, p.pool);
  auto e = ctx.leaky_relu(
      ctx.edge_scores(ctx.attention_scores(z, p.att_src), ctx.attention_scores(z, p.att_dst), b.graph), 0.2f);
  auto pooled = ctx.aggregate(ctx.edge_softmax(e, b.graph, 0), z, b.graph);  // [N, 3 F], non-zero on sentence rows
  GoalOutputs<typename Ctx::Var> out;
  out.task = ctx.bias_add(ctx.linear(ctx.gather_rows(pooled, b.sentence_rows), p.task_w), p.task_b);
  for (size_t k = 0; k < kGoalPointers; ++k) {
    auto query = ctx.gather_rows(ctx.linear(pooled, p.query[k]), b.sentence_of);
    auto score = ctx.add(ctx.row_sum(ctx.hadamard(ctx.linear(h, p.key[k]), query)), ctx.linear(h, p.word[k]));
    out.pointers[k] = ctx.gather_rows(score, b.pointer_rows);
  }
  return out;
}

// The goal parser as one safetensors file: the parameters, the token table (the words the model
// knows, with their GloVe rows, "token_vectors" [V, token_dim]), the vocabulary that turns a
// pointed word into a type, and metadata: gnnav_kind "goal_parser", gnnav_format_version,
// gnnav_goal_config, gnnav_tokens (JSON array), gnnav_goal_vocabulary (JSON) and
// gnnav_checksum (FNV-1a 64 of the tensor data).
//
// An ensemble (gnnav_format_version 3, gnnav_goal_members K) carries K parameter sets of one
// config, trained from different seeds: member 0's tensors under the names above, member k's
// under "member<k>.<name>", after token_vectors. A single model is written as version 2,
// byte for byte as before, and both versions are read.
struct GoalModelFile {
  explicit GoalModelFile(const GoalModelConfig& c) : params(c) {}
  GoalParameters params;                 // member 0
  std::vector<GoalParameters> ensemble;  // members 1..K-1 (same config): empty for a single model
  std::vector<std::string> tokens;
  Matrix<float> token_vectors;
  GoalVocabulary vocabulary;
  std::map<std::string, std::string> metadata;  // extra keys (training summary)
};
std::string serialize_goal_model(const GoalModelFile& m);
GoalModelFile parse_goal_model(std::string_view bytes,
                               const std::string& name);  // validates everything; throws gnnav::Error

// One sentence's answer: the task, and the word each pointer chose (an index into the
// sentence's words, -1 for its own row: no word names the slot), each with its probability.
struct GoalPrediction {
  int task = 0, object_word = -1, subject_word = -1;
  std::array<double, kGoalSlots> probability{};  // task, object pointer, subject pointer
};

// The model's prediction, for the runtime and the trainer's accuracy alike. Every member runs
// the forward pass; their softmax probabilities are averaged (the task's, and each pointer's
// over the words and the sentence's own row) and each slot takes its likeliest answer. Averaging
// members trained from different seeds cancels much of what one seed gets wrong by chance
// (docs/instructions.md). A single model is its own argmax. Parameters are bound once; a
// prediction reuses the context's memory.
class GoalPredictor {
 public:
  explicit GoalPredictor(const GoalModelFile& m);
  GoalPrediction predict(const Matrix<float>& words);  // [words, token_dim]: the sentence's rows

 private:
  PlainContext<float> ctx_;
  std::vector<GoalParamVars<int>> members_;
  size_t mark_ = 0;
  int token_dim_ = 0;
};

}  // namespace gnnav::models
