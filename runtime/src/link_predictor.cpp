#include "gnnav/runtime/link_predictor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "gnnav/common/error.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/scoped_threads.h"

namespace gnnav::runtime {
namespace {

// Capacities grow by a quarter beyond what is needed, in steps of 16, and never shrink: a
// scene that grows by one object per query crosses a capacity only now and then.
int32_t grown(int32_t capacity, int32_t needed) {
  if (needed <= capacity) return capacity;
  return (needed + needed / 4 + 15) / 16 * 16;
}

// Each candidate's share: the softmax of the support logits over the candidates (out[i] was
// scored in row i), or the link probability without a support head.
void shares(std::vector<Ranked>& out, const models::Matrix<float>* support) {
  if (support == nullptr) {
    for (Ranked& r : out) r.share = r.probability;
    return;
  }
  float top = -std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < out.size(); ++i) top = std::max(top, (*support)(static_cast<Eigen::Index>(i), 0));
  double sum = 0;
  for (size_t i = 0; i < out.size(); ++i)
    sum += out[i].share = std::exp(static_cast<double>((*support)(static_cast<Eigen::Index>(i), 0) - top));
  for (Ranked& r : out) r.share /= sum;
}

}  // namespace

void Explanation::offer(Neighbour n) {
  if (count == kMax && n.weight <= items[kMax - 1].weight) return;
  int i = count < kMax ? count++ : kMax - 1;
  for (; i > 0 && items[static_cast<size_t>(i - 1)].weight < n.weight; --i)
    items[static_cast<size_t>(i)] = items[static_cast<size_t>(i - 1)];
  items[static_cast<size_t>(i)] = n;
}

LinkPredictor::LinkPredictor(const RuntimeModel& model) : model_(&model) {
  const auto& file = model.file();
  const auto& config = file.params.config;
  params_ = models::bind_parameters(ctx_, file.params);
  // Every category's node features (GloVe rows, learned rows, or both: both are indexed by
  // category), projected by the first layer once.
  const int glove = config.uses_glove() ? ctx_.constant(file.node_features) : -1;
  projection_ = ctx_.linear(models::node_features(ctx_, config, params_, glove), params_.lin[0]);
  if (config.has_support_head()) {
    // The support head reads categories encoded alone (models::score_support): the same for
    // every scene, so once here.
    const auto vocab = static_cast<int32_t>(file.vocabulary.size());
    const auto alone = models::MessageGraph::from_undirected(vocab, {}, config.self_loops);
    alone_ = models::encode_projected(ctx_, config, params_, projection_, alone);
  }
  mark_ = ctx_.mark();
}

std::vector<Ranked> LinkPredictor::rank(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) {
  std::vector<Ranked> out;
  rank(scene, target, candidates, out);
  return out;
}

void LinkPredictor::rank(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates,
                         std::vector<Ranked>& out) {
  check_query(scene, target, candidates);
  const int32_t target_node = place_nodes(scene, target);
  choose_pairs(target_node, candidates);
  join_nodes(scene, target_node + 1);
  const ForwardVars vars = forward(scene, target, target_node + 1);
  collect_ranking(vars, out);
}

void LinkPredictor::check_query(const SceneGraph& scene, int32_t target, const std::vector<int>& candidates) const {
  const int32_t vocab = static_cast<int32_t>(model_->file().vocabulary.size());
  if (target < 0 || target >= vocab) throw Error("link predictor: the target is not a category of the model");
  for (int c : candidates)
    if (c < 0 || c >= scene.size())
      throw Error("link predictor: candidate " + std::to_string(c) + " is not in the scene");
}

// Graph nodes: the scene objects that map to a category, then the target, then padding.
int32_t LinkPredictor::place_nodes(const SceneGraph& scene, int32_t target) {
  const int32_t vocab = static_cast<int32_t>(model_->file().vocabulary.size());
  node_of_.assign(static_cast<size_t>(scene.size()), -1);
  categories_.clear();
  object_of_.clear();
  for (int id = 0; id < scene.size(); ++id) {
    const int32_t c = scene.object(id).category;
    if (c < 0) continue;
    if (c >= vocab)
      throw Error("link predictor: object '" + scene.object(id).label + "' has a category outside the model");
    node_of_[static_cast<size_t>(id)] = static_cast<int>(categories_.size());
    categories_.push_back(c);
    object_of_.push_back(id);
  }
  const int32_t target_node = static_cast<int32_t>(categories_.size());
  categories_.push_back(target);
  node_capacity_ = grown(node_capacity_, target_node + 2);  // at least one padding node
  return target_node;
}

// The nodes whose last-layer embedding is read: the scored candidates and the target.
void LinkPredictor::choose_pairs(int32_t target_node, const std::vector<int>& candidates) {
  read_.assign(static_cast<size_t>(node_capacity_), 0);
  read_[static_cast<size_t>(target_node)] = 1;
  pairs_.clear();
  scored_.clear();
  for (int c : candidates) {
    const int node = node_of_[static_cast<size_t>(c)];
    if (node < 0) continue;
    pairs_.push_back({target_node, node});
    scored_.push_back(c);
    read_[static_cast<size_t>(node)] = 1;
  }
  pair_capacity_ = grown(pair_capacity_, static_cast<int32_t>(pairs_.size()));
  while (static_cast<int32_t>(pairs_.size()) < pair_capacity_) pairs_.push_back({target_node, target_node});
}

// Message edges (dst, src): both directions of each join and self loops; the last layer's are
// those into read nodes. Each list is padded with self loops of the dump node (the last
// padding node) up to its capacity (they reach no real node).
void LinkPredictor::join_nodes(const SceneGraph& scene, int32_t real_nodes) {
  const int32_t dump = node_capacity_ - 1;
  directed_.clear();
  directed_last_.clear();
  auto add = [&](int32_t dst, int32_t src) {
    directed_.push_back({dst, src});
    if (read_[static_cast<size_t>(dst)]) directed_last_.push_back({dst, src});
  };
  for (const auto& [a, b] : scene.edges()) {
    const int na = node_of_[static_cast<size_t>(a)], nb = node_of_[static_cast<size_t>(b)];
    if (na < 0 || nb < 0) continue;
    add(na, nb);
    add(nb, na);
  }
  if (model_->file()
          .params.config.self_loops)  // padding nodes need none: with no incoming edges they output the bias only
    for (int32_t i = 0; i < real_nodes; ++i) add(i, i);
  auto pad = [dump](std::vector<std::array<int32_t, 2>>& edges, int32_t& capacity) {
    capacity = grown(capacity, static_cast<int32_t>(edges.size()) + 1);
    while (static_cast<int32_t>(edges.size()) < capacity) edges.push_back({dump, dump});
  };
  pad(directed_, edge_capacity_);
  pad(directed_last_, last_edge_capacity_);
  graph_.assign(node_capacity_, directed_);
  graph_last_.assign(node_capacity_, directed_last_);
}

LinkPredictor::ForwardVars LinkPredictor::forward(const SceneGraph& scene, int32_t target, int32_t real_nodes) {
  // A robot's scene graph (about 100 nodes) is far too small for threads, and our own kernels
  // stay on one below models::kParallelRows, but Eigen forks its GEMM for any product over
  // 50,000 multiply-adds: with two threads a query took 29% longer than with one
  // (BM_ObserveThenNextArea, docs/benchmarks.md). The caller's setting comes back afterwards.
  std::optional<models::ScopedThreads> one_thread;
  if (real_nodes < models::kParallelRows) one_thread.emplace(1);
  const auto& config = model_->file().params.config;
  // Z0: each node's category row of the projection; padding rows are zero.
  ctx_.rewind(mark_);
  const int proj_cols = static_cast<int>(ctx_.value(projection_).cols());
  const int z0 = ctx_.scratch(node_capacity_, proj_cols);
  {
    models::Matrix<float>& z = ctx_.mutable_value(z0);
    const models::Matrix<float>& table = ctx_.value(projection_);
    for (int32_t i = 0; i < real_nodes; ++i) z.row(i) = table.row(categories_[static_cast<size_t>(i)]);
    z.bottomRows(node_capacity_ - real_nodes).setZero();
  }
  const int h = models::encode_projected(ctx_, config, params_, z0, graph_, &graph_last_);
  ForwardVars vars;
  vars.logits = models::score_pairs(ctx_, config, params_, h, pairs_);
  if (config.has_support_head()) vars.support = support_logits(scene, target);
  return vars;
}

int LinkPredictor::support_logits(const SceneGraph& scene, int32_t target) {
  support_targets_.clear();
  support_candidates_.clear();
  for (const int c : scored_) {
    support_targets_.push_back(target);
    support_candidates_.push_back(scene.object(c).category);
  }
  // Padded like the pairs, so the shapes and memory repeat from query to query.
  support_targets_.resize(static_cast<size_t>(pair_capacity_), target);
  support_candidates_.resize(static_cast<size_t>(pair_capacity_), target);
  return models::score_support(ctx_, model_->file().params.config, params_, alone_, alone_, support_targets_,
                               support_candidates_);
}

void LinkPredictor::collect_ranking(const ForwardVars& vars, std::vector<Ranked>& out) {
  const auto& file = model_->file();
  // References into the context only now: a new slot can move every matrix.
  const models::Matrix<float>& logits = ctx_.value(vars.logits);
  const models::Matrix<float>& alpha = ctx_.value(ctx_.attention(file.params.config.layers.size() - 1));
  const models::Matrix<float>* support = vars.support >= 0 ? &ctx_.value(vars.support) : nullptr;

  out.clear();
  for (size_t i = 0; i < scored_.size(); ++i) {
    Ranked r;
    r.object = scored_[i];
    r.logit = logits(static_cast<Eigen::Index>(i), 0);
    r.probability = file.calibration.probability(r.logit);
    const int node = node_of_[static_cast<size_t>(r.object)];
    for (int32_t k = graph_last_.dst_begin[node]; k < graph_last_.dst_begin[node + 1]; ++k)
      if (graph_last_.src[k] != node)
        r.because.offer({object_of_[static_cast<size_t>(graph_last_.src[k])], alpha.row(k).mean()});
    out.push_back(r);
  }
  shares(out, support);
  // std::sort, not stable_sort: the latter takes a heap buffer. The id tie-break makes the
  // order total, so it is deterministic all the same.
  std::sort(out.begin(), out.end(), [](const Ranked& a, const Ranked& b) {
    return a.share != b.share ? a.share > b.share : a.object < b.object;
  });
}

}  // namespace gnnav::runtime
