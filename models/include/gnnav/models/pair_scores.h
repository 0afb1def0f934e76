#pragma once
// Link logits between categories of a model's vocabulary, with the whole vocabulary as the
// graph: node i is category i, its features are the model's (GloVe rows, learned rows or
// both), and messages pass over `graph` (a co-occurrence graph's edges, or none at all, when
// each category is judged from its own features, as the runtime judges an unseen target).
// The trainer measures its splits with it, and the evaluation scores AI2-THOR pairs with it.
#include <array>
#include <cstdint>
#include <vector>

#include "gnnav/models/message_graph.h"
#include "gnnav/models/parameters.h"
#include "gnnav/models/tensor.h"

namespace gnnav::models {

// logits[b] for pairs[b] = (u, v), u and v node ids of `graph` (< graph.num_nodes). `glove`
// is [num_nodes, glove_dim] (empty with learned features only).
std::vector<double> vocabulary_pair_logits(const ModelParameters& params, const Matrix<float>& glove,
                                           const MessageGraph& graph, const std::vector<std::array<int32_t, 2>>& pairs);

// The support head's logits s(targets[b], candidates[b]) (gat_model.h, score_support), both
// encoded from their own features alone (score_support's inputs: no messages). Throws
// gnnav::Error when the model has no support head.
std::vector<double> vocabulary_support_logits(const ModelParameters& params, const Matrix<float>& glove,
                                              const std::vector<int32_t>& targets,
                                              const std::vector<int32_t>& candidates);

}  // namespace gnnav::models
