#include "gnnav/runtime/scene_encoder.h"

#include <string>

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

// Node-indexed matrices grow by a quarter beyond the need, in steps of 16, and never shrink.
void ensure_rows(models::Matrix<float>& m, int rows, Eigen::Index cols) {
  if (m.rows() >= rows && m.cols() == cols) return;
  m.conservativeResize((rows + rows / 4 + 15) / 16 * 16, cols);
}

// The width of layer l's output: heads x channels, or channels when the heads are averaged.
Eigen::Index output_width(const models::GatLayerConfig& layer) {
  return layer.concat ? static_cast<Eigen::Index>(layer.heads) * layer.channels : layer.channels;
}

}  // namespace

void Explanation::offer(Neighbour n) {
  if (count == kMax && n.weight <= items[kMax - 1].weight) return;
  int i = count < kMax ? count++ : kMax - 1;
  for (; i > 0 && items[static_cast<size_t>(i - 1)].weight < n.weight; --i)
    items[static_cast<size_t>(i)] = items[static_cast<size_t>(i - 1)];
  items[static_cast<size_t>(i)] = n;
}

SceneEncoder::SceneEncoder(const models::ModelFile& file, const models::Matrix<float>& projection)
    : file_(&file), projection_(&projection) {
  const size_t layers = file.params.config.layers.size();
  for (size_t l = 0; l < layers; ++l) {
    layer_pools_.emplace_back(file.params);
    projection_pools_.emplace_back(file.params);
  }
  latest_.z.resize(layers);
  known_.z.resize(layers);
}

bool SceneEncoder::Encoding::extended_by(const SceneGraph& scene) const {
  return objects >= 0 && objects <= scene.size() && scene.fingerprint(objects) == fingerprint;
}

void SceneEncoder::Encoding::copy_from(const Encoding& other) {
  objects = other.objects;
  edges = other.edges;
  fingerprint = other.fingerprint;
  node_of = other.node_of;
  object_of = other.object_of;
  category = other.category;
  version = other.version;
  because = other.because;
  first_join = other.first_join;
  last_join = other.last_join;
  next_join = other.next_join;
  join_to = other.join_to;
  const int n = other.nodes();
  auto copy_rows = [n](models::Matrix<float>& to, const models::Matrix<float>& from) {
    if (from.rows() == 0) return;
    ensure_rows(to, static_cast<int>(from.rows()), from.cols());
    to.topRows(n) = from.topRows(n);
  };
  for (size_t l = 1; l < z.size(); ++l) copy_rows(z[l], other.z[l]);
  copy_rows(out, other.out);
}

void SceneEncoder::keep(const SceneGraph& scene) {
  if (known_.extended_by(scene) && known_.objects == scene.size()) return;
  std::vector<char> every(static_cast<size_t>(scene.size()), 1);
  update(scene, every);
  known_.copy_from(latest_);
}

void SceneEncoder::update(const SceneGraph& scene, const std::vector<char>& read) {
  start_from(scene);
  const int first = latest_.objects;
  latest_.objects = -1;  // until the update is whole: an exception leaves nothing to extend
  add_nodes(scene, first);
  index_joins(scene);
  const size_t layers = file_->params.config.layers.size();
  for (size_t l = 0; l < layers; ++l) {
    if (l > 0) spread_changes();
    choose_rows(l, read);
    if (!rows_.empty()) encode_rows(l);
  }
  latest_.objects = scene.size();
  latest_.edges = scene.edges().size();
  latest_.fingerprint = scene.fingerprint();
}

// The latest encoding when the scene extends it, else the kept one, else nothing.
void SceneEncoder::start_from(const SceneGraph& scene) {
  if (latest_.extended_by(scene)) return;
  if (known_.extended_by(scene)) {
    latest_.copy_from(known_);
    return;
  }
  latest_.objects = 0;
  latest_.edges = 0;
  latest_.fingerprint = scene.fingerprint(0);
  latest_.node_of.clear();
  latest_.object_of.clear();
  latest_.category.clear();
  latest_.version.clear();
  latest_.because.clear();
  latest_.first_join.clear();
  latest_.last_join.clear();
  latest_.next_join.clear();
  latest_.join_to.clear();
}

void SceneEncoder::Encoding::add_join(int from, int to) {
  const int k = static_cast<int>(join_to.size());
  join_to.push_back(to);
  next_join.push_back(-1);
  int& last = last_join[static_cast<size_t>(from)];
  (last < 0 ? first_join[static_cast<size_t>(from)] : next_join[static_cast<size_t>(last)]) = k;
  last = k;
}

// Nodes for the objects from `first` on; the changed nodes (C) are they and the ends of the
// new joins.
void SceneEncoder::add_nodes(const SceneGraph& scene, int first) {
  const auto vocab = static_cast<int32_t>(file_->vocabulary.size());
  for (int id = first; id < scene.size(); ++id)  // checked before anything changes
    if (scene.object(id).category >= vocab)
      throw Error("link predictor: object '" + scene.object(id).label + "' has a category outside the model");
  Encoding& e = latest_;
  changed_.assign(static_cast<size_t>(e.nodes()), 0);
  for (int id = first; id < scene.size(); ++id) {
    const int32_t c = scene.object(id).category;
    e.node_of.push_back(c < 0 ? -1 : e.nodes());
    if (c < 0) continue;
    e.object_of.push_back(id);
    e.category.push_back(c);
    e.version.push_back(0);
    e.because.emplace_back();
    e.first_join.push_back(-1);
    e.last_join.push_back(-1);
    changed_.push_back(1);
  }
  const auto& layers = file_->params.config.layers;
  for (size_t l = 1; l < layers.size(); ++l)
    ensure_rows(e.z[l], e.nodes(), static_cast<Eigen::Index>(layers[l].heads) * layers[l].channels);
  ensure_rows(e.out, e.nodes(), output_width(layers.back()));
  const auto& edges = scene.edges();
  for (size_t k = e.edges; k < edges.size(); ++k) {
    const int na = node(edges[k][0]), nb = node(edges[k][1]);
    if (na >= 0 && nb >= 0) changed_[static_cast<size_t>(na)] = changed_[static_cast<size_t>(nb)] = 1;
  }
}

// The joins added since the last update, appended to both ends' lists (both directions of each
// join in turn, as a pass over the whole scene lists them).
void SceneEncoder::index_joins(const SceneGraph& scene) {
  const auto& edges = scene.edges();
  for (size_t k = latest_.edges; k < edges.size(); ++k) {
    const int na = node(edges[k][0]), nb = node(edges[k][1]);
    if (na < 0 || nb < 0) continue;
    latest_.add_join(na, nb);
    latest_.add_join(nb, na);
  }
}

// D_l = D_(l-1) + its neighbours.
void SceneEncoder::spread_changes() {
  spread_ = changed_;
  for (size_t v = 0; v < changed_.size(); ++v)
    if (changed_[v])
      for (int k = latest_.first_join[v]; k >= 0; k = latest_.next_join[static_cast<size_t>(k)])
        spread_[static_cast<size_t>(latest_.join_to[static_cast<size_t>(k)])] = 1;
  changed_.swap(spread_);
}

// The rows a layer computes: the changed ones; for the last layer only those read, and the read
// ones never computed.
void SceneEncoder::choose_rows(size_t layer, const std::vector<char>& read) {
  const bool last = layer + 1 == file_->params.config.layers.size();
  rows_.clear();
  for (int v = 0; v < latest_.nodes(); ++v) {
    const auto i = static_cast<size_t>(v);
    if (!last) {
      if (changed_[i]) rows_.push_back(v);
      continue;
    }
    const bool is_read = read[static_cast<size_t>(latest_.object_of[i])] != 0;
    // A changed row nobody reads now is not computed, so its kept embedding is stale: marked as
    // never computed, it is computed when a later query reads it.
    if (changed_[i] && !is_read) latest_.version[i] = 0;
    if (is_read && (changed_[i] || latest_.version[i] == 0)) rows_.push_back(v);
  }
}

// One layer's pass over the rows and their sources. Local ids: the rows first, then each
// source as it is first met. Each row's messages come in the order a pass over the whole scene
// lists them (its joins in the scene's order, then its self loop), so every row sums them in
// the same order.
void SceneEncoder::encode_rows(size_t layer) {
  local_of_.assign(static_cast<size_t>(latest_.nodes()), -1);
  local_.clear();
  for (int v : rows_) local_of_[static_cast<size_t>(v)] = static_cast<int>(local_.size()), local_.push_back(v);
  directed_.clear();
  const bool self_loops = file_->params.config.self_loops;
  for (size_t i = 0; i < rows_.size(); ++i) {
    const auto v = static_cast<size_t>(rows_[i]);
    for (int k = latest_.first_join[v]; k >= 0; k = latest_.next_join[static_cast<size_t>(k)]) {
      const int from = latest_.join_to[static_cast<size_t>(k)];
      int& src = local_of_[static_cast<size_t>(from)];
      if (src < 0) src = static_cast<int>(local_.size()), local_.push_back(from);
      directed_.push_back({static_cast<int32_t>(i), src});
    }
    if (self_loops) directed_.push_back({static_cast<int32_t>(i), static_cast<int32_t>(i)});
  }

  ContextPool::Context& c =
      layer_pools_[layer].for_size(static_cast<int32_t>(local_.size()) + 1, static_cast<int32_t>(directed_.size()));
  ContextPool::seal_graph(c, directed_);
  const int z = c.ctx.scratch(c.rows, layer == 0 ? projection_->cols() : latest_.z[layer].cols());
  gather_inputs(c, layer, z);
  const int out = models::gat_layer(c.ctx, file_->params.config, c.params, layer, z, c.graph);
  if (layer + 1 < file_->params.config.layers.size())
    project_rows(layer + 1, c.ctx.value(out));
  else
    store_outputs(c, c.ctx.value(out), layer);
}

// The pass's inputs: layer 0's from the category table, later layers' from the kept projections.
void SceneEncoder::gather_inputs(ContextPool::Context& c, size_t layer, int z) {
  models::Matrix<float>& m = c.ctx.mutable_value(z);
  for (size_t i = 0; i < local_.size(); ++i) {
    const auto v = static_cast<size_t>(local_[i]);
    if (layer == 0)
      m.row(static_cast<Eigen::Index>(i)) = projection_->row(latest_.category[v]);
    else
      m.row(static_cast<Eigen::Index>(i)) = latest_.z[layer].row(static_cast<Eigen::Index>(v));
  }
  m.bottomRows(c.rows - static_cast<Eigen::Index>(local_.size())).setZero();
}

// The rows' outputs h projected by the next layer's weights, kept per node. In a context of
// the projection's own pool: h lives in the layer's context, which must not be rewound yet.
void SceneEncoder::project_rows(size_t next_layer, const models::Matrix<float>& h) {
  const auto n = static_cast<Eigen::Index>(rows_.size());
  ContextPool::Context& p = projection_pools_[next_layer].for_size(static_cast<int32_t>(n));
  const int x = p.ctx.scratch(p.rows, h.cols());
  models::Matrix<float>& m = p.ctx.mutable_value(x);
  m.topRows(n) = h.topRows(n);
  m.bottomRows(p.rows - n).setZero();
  const models::Matrix<float>& z = p.ctx.value(p.ctx.linear(x, p.params.lin[next_layer]));
  for (Eigen::Index i = 0; i < n; ++i) latest_.z[next_layer].row(rows_[static_cast<size_t>(i)]) = z.row(i);
}

// The last layer's rows: their embeddings, a new version each, and the neighbours whose
// messages weighed most (attention averaged over heads; the self loop is not a neighbour).
void SceneEncoder::store_outputs(ContextPool::Context& c, const models::Matrix<float>& h, size_t layer) {
  const models::Matrix<float>& alpha = c.ctx.value(c.ctx.attention(layer));
  const models::MessageGraph& g = c.graph;
  for (size_t i = 0; i < rows_.size(); ++i) {
    const auto v = static_cast<size_t>(rows_[i]);
    latest_.out.row(static_cast<Eigen::Index>(v)) = h.row(static_cast<Eigen::Index>(i));
    latest_.version[v] = next_version_++;
    Explanation e;
    for (int32_t k = g.dst_begin[i]; k < g.dst_begin[i + 1]; ++k)
      if (g.src[k] != static_cast<int32_t>(i))
        e.offer({latest_.object_of[static_cast<size_t>(local_[static_cast<size_t>(g.src[k])])], alpha.row(k).mean()});
    latest_.because[v] = e;
  }
}

}  // namespace gnnav::runtime
