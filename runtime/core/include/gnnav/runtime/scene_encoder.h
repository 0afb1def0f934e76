#pragma once
// The GAT encoding of a growing scene graph, kept between queries and brought up to date by
// encoding again only what changed. A robot's scene only grows (SceneGraph::add), and a GAT
// layer's output at a node depends on its own and its neighbours' inputs alone, so with C the
// nodes that are new or got a new join,
//   layer 0's output changes exactly at    D_0 = C,
//   layer l's output changes exactly at    D_l = D_(l-1) + the neighbours of D_(l-1),
// and a query encodes, per layer, only the rows of D_l (the last layer only those of D_l that
// are read, plus read nodes never encoded), over the messages into them. A new object joins
// the few objects within a metre of it, so a query on a room of 100 objects encodes a handful
// of rows instead of all of them.
//
// Each pass is models::gat_layer itself, on a small graph of the rows and their sources, with
// the sources' inputs taken from the kept per-node projections: the same arithmetic as a pass
// over the whole scene, row for row, up to the order of a float sum in a matrix product.
//
// Two encodings are kept: the latest (which the next query extends when its scene extends it)
// and, after keep(), one of a home's known objects, from which every search in that home
// starts. Anything else is encoded from scratch. A scene is recognised by its fingerprint
// (SceneGraph::fingerprint), never by its address.
#include <array>
#include <cstdint>
#include <vector>

#include "gnnav/models/model_file.h"
#include "gnnav/runtime/context_pool.h"
#include "gnnav/runtime/scene_graph.h"

namespace gnnav::runtime {

struct Neighbour {
  int object = -1;    // scene object id
  double weight = 0;  // attention weight (mean over heads) of its message
};

// The strongest few neighbours, strongest first, in fixed storage (a ranking allocates nothing).
struct Explanation {
  static constexpr int kMax = 3;
  std::array<Neighbour, kMax> items{};
  int count = 0;
  const Neighbour* begin() const { return items.data(); }
  const Neighbour* end() const { return items.data() + count; }
  size_t size() const { return static_cast<size_t>(count); }
  bool empty() const { return count == 0; }
  const Neighbour& operator[](size_t i) const { return items[i]; }
  // Keeps n if it is among the kMax strongest so far.
  void offer(Neighbour n);
};

class SceneEncoder {
 public:
  // `file` and `projection` must outlive the encoder. `projection` is every category's
  // first-layer projection [vocabulary, H0*F0] (models::encode_projected's Z0 table; shared,
  // RuntimeModel::category_tables).
  SceneEncoder(const models::ModelFile& file, const models::Matrix<float>& projection);

  // Brings the encoding up to `scene`. Afterwards, for every node whose object has read[id]
  // set, embedding() is the last layer's output over the whole scene graph.
  void update(const SceneGraph& scene, const std::vector<char>& read);
  // Encodes `scene` whole (every node read) and keeps it as the home's known objects, unless
  // it is already kept.
  void keep(const SceneGraph& scene);

  // Node of a scene object, or -1 for an object without a category.
  int node(int object) const { return latest_.node_of[static_cast<size_t>(object)]; }
  int32_t category(int node) const { return latest_.category[static_cast<size_t>(node)]; }
  auto embedding(int node) const { return latest_.out.row(node); }
  // Changes whenever the node's embedding is computed again (unique across both encodings; 0
  // before the first), so a caller may keep what it derived from an embedding.
  uint64_t version(int node) const { return latest_.version[static_cast<size_t>(node)]; }
  // The node's version in the kept encoding of the known objects (0 when it has none): equal to
  // version(node) while this search has not changed the node.
  uint64_t known_version(int node) const {
    const auto i = static_cast<size_t>(node);
    return i < known_.version.size() ? known_.version[i] : 0;
  }
  const Explanation& because(int node) const { return latest_.because[static_cast<size_t>(node)]; }

 private:
  struct Encoding {
    int objects = -1;  // scene objects encoded; -1: nothing
    size_t edges = 0;  // scene joins encoded (a prefix of SceneGraph::edges())
    uint64_t fingerprint = 0;
    std::vector<int> node_of, object_of;   // per object; per node
    std::vector<int32_t> category;         // per node
    std::vector<models::Matrix<float>> z;  // [l], l >= 1: layer l's projected input, per node
    models::Matrix<float> out;             // the last layer's output, per node
    std::vector<uint64_t> version;
    std::vector<Explanation> because;
    // Each node's neighbours in the order of the scene's joins (the order in which a pass over
    // the whole scene lists the messages into it), as lists the next joins extend: a query
    // indexes its new joins only, not the scene's all over again.
    std::vector<int> first_join, last_join;  // per node: its first and last half-join, -1: none
    std::vector<int> next_join, join_to;     // per half-join: the node's next one; the neighbour
    int nodes() const { return static_cast<int>(object_of.size()); }
    void add_join(int from, int to);
    bool extended_by(const SceneGraph& scene) const;
    void copy_from(const Encoding& other);
  };
  void start_from(const SceneGraph& scene);
  void add_nodes(const SceneGraph& scene, int first);
  void index_joins(const SceneGraph& scene);
  void spread_changes();
  void choose_rows(size_t layer, const std::vector<char>& read);
  void encode_rows(size_t layer);
  void gather_inputs(ContextPool::Context& c, size_t layer, int z);
  void project_rows(size_t next_layer, const models::Matrix<float>& h);
  void store_outputs(ContextPool::Context& c, const models::Matrix<float>& h, size_t layer);

  const models::ModelFile* file_;
  const models::Matrix<float>* projection_;
  std::vector<ContextPool> layer_pools_, projection_pools_;  // per layer
  Encoding latest_, known_;
  uint64_t next_version_ = 1;
  // Per-update workspace, kept for its memory.
  std::vector<char> changed_, spread_, in_rows_;
  std::vector<int> local_of_, local_, rows_;  // per node; the pass's rows then its sources
  std::vector<std::array<int32_t, 2>> directed_;
};

}  // namespace gnnav::runtime
