#include "gnnav/runtime/link_predictor.h"

#include <algorithm>

#include "gnnav/common/error.h"
#include "gnnav/models/gat_model.h"

namespace gnnav::runtime {

std::vector<Ranked> LinkPredictor::rank(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) const {
  const auto& file = model_->file();
  const auto& config = file.params.config;
  const int32_t vocab = static_cast<int32_t>(file.vocabulary.size());
  if (target < 0 || target >= vocab) throw Error("link predictor: the target is not a category of the model");
  // Graph nodes: the scene objects that map to a category, then the target.
  std::vector<int> node_of(static_cast<size_t>(scene.size()), -1);
  std::vector<int32_t> categories;
  std::vector<int> object_of;
  for (int id = 0; id < scene.size(); ++id) {
    if (scene.object(id).category < 0) continue;
    if (scene.object(id).category >= vocab) throw Error("link predictor: object '" + scene.object(id).label + "' has a category outside the model");
    node_of[static_cast<size_t>(id)] = static_cast<int>(categories.size());
    categories.push_back(scene.object(id).category);
    object_of.push_back(id);
  }
  const int target_node = static_cast<int>(categories.size());
  categories.push_back(target);
  std::vector<std::array<uint32_t, 2>> edges;
  for (const auto& [a, b] : scene.edges())
    if (node_of[static_cast<size_t>(a)] >= 0 && node_of[static_cast<size_t>(b)] >= 0)
      edges.push_back({static_cast<uint32_t>(node_of[static_cast<size_t>(a)]), static_cast<uint32_t>(node_of[static_cast<size_t>(b)])});
  const auto mg = models::MessageGraph::from_undirected(static_cast<int32_t>(categories.size()), edges, config.self_loops);

  models::PlainContext<float> ctx;
  ctx.keep_attention = true;
  auto pv = models::bind_parameters(ctx, file.params);
  models::Matrix<float> glove;
  if (config.uses_glove()) {
    glove.resize(static_cast<Eigen::Index>(categories.size()), file.node_features.cols());
    for (size_t i = 0; i < categories.size(); ++i) glove.row(static_cast<Eigen::Index>(i)) = file.node_features.row(categories[i]);
  }
  if (config.uses_learned()) {
    // The embedding is indexed by node; here the nodes are scene objects, so gather the rows.
    models::Matrix<float> e(static_cast<Eigen::Index>(categories.size()), pv.embedding.cols());
    for (size_t i = 0; i < categories.size(); ++i) e.row(static_cast<Eigen::Index>(i)) = pv.embedding.row(categories[i]);
    pv.embedding = std::move(e);
  }
  const auto x = models::node_features(ctx, config, pv, glove);
  const auto h = models::encode(ctx, config, pv, x, mg);
  std::vector<std::array<int32_t, 2>> pairs;
  std::vector<int> scored;
  for (int c : candidates) {
    if (c < 0 || c >= scene.size()) throw Error("link predictor: candidate " + std::to_string(c) + " is not in the scene");
    if (node_of[static_cast<size_t>(c)] < 0) continue;
    pairs.push_back({target_node, node_of[static_cast<size_t>(c)]});
    scored.push_back(c);
  }
  const auto z = models::score_pairs(ctx, config, pv, h, pairs);
  const models::Matrix<float>& alpha = ctx.attention.back();
  std::vector<Ranked> out;
  for (size_t i = 0; i < scored.size(); ++i) {
    Ranked r;
    r.object = scored[i];
    r.logit = z(static_cast<Eigen::Index>(i), 0);
    r.probability = file.calibration.probability(r.logit);
    const int node = node_of[static_cast<size_t>(scored[i])];
    for (int32_t k = mg.dst_begin[node]; k < mg.dst_begin[node + 1]; ++k)
      if (mg.src[k] != node) r.because.emplace_back(object_of[static_cast<size_t>(mg.src[k])], alpha.row(k).mean());
    std::sort(r.because.begin(), r.because.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    if (r.because.size() > 3) r.because.resize(3);
    out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(), [](const Ranked& a, const Ranked& b) { return a.probability > b.probability; });
  return out;
}

}  // namespace gnnav::runtime
