#include "gnnav/models/pair_scores.h"

#include "gnnav/common/error.h"
#include "gnnav/models/gat_model.h"

namespace gnnav::models {

std::vector<double> vocabulary_pair_logits(const ModelParameters& params, const Matrix<float>& glove,
                                           const MessageGraph& graph,
                                           const std::vector<std::array<int32_t, 2>>& pairs) {
  PlainContext<float> ctx;
  const auto pv = bind_parameters(ctx, params);
  const auto x = node_features(ctx, params.config, pv, ctx.constant(glove));
  const auto& z = ctx.value(score_pairs(ctx, params.config, pv, encode(ctx, params.config, pv, x, graph), pairs));
  std::vector<double> out(static_cast<size_t>(z.rows()));
  for (Eigen::Index i = 0; i < z.rows(); ++i) out[static_cast<size_t>(i)] = z(i, 0);
  return out;
}

std::vector<double> vocabulary_support_logits(const ModelParameters& params, const Matrix<float>& glove,
                                              const std::vector<int32_t>& targets,
                                              const std::vector<int32_t>& candidates) {
  if (!params.config.has_support_head()) throw Error("support logits: the model has no support head");
  PlainContext<float> ctx;
  const auto pv = bind_parameters(ctx, params);
  const auto x = node_features(ctx, params.config, pv, ctx.constant(glove));
  const auto rows = static_cast<int32_t>(ctx.value(x).rows());
  const auto alone = MessageGraph::from_undirected(rows, {}, params.config.self_loops);
  const auto h_alone = encode(ctx, params.config, pv, x, alone);
  const auto& z = ctx.value(score_support(ctx, params.config, pv, h_alone, h_alone, targets, candidates));
  std::vector<double> out(static_cast<size_t>(z.rows()));
  for (Eigen::Index i = 0; i < z.rows(); ++i) out[static_cast<size_t>(i)] = z(i, 0);
  return out;
}

}  // namespace gnnav::models
