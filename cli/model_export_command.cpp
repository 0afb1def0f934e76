// `gnnav model export MODEL --torch --out FILE.safetensors [--graph DIR]`: the model under
// PyTorch Geometric's names and shapes (models/torch_layout.h), for PyTorch users; with a
// graph, also the messages to run it on and gnnav's own logits for that graph's test pairs,
// so a port can check itself against them (docs/train.md, "PyTorch").
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/models/model_file.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/models/safetensors.h"
#include "gnnav/models/torch_layout.h"

namespace gnnav::cli {
namespace {

struct ModelExportArgs {
  std::string model, out, graph;
  bool torch = false, quiet = false;
};

// Keeps the bytes of every tensor alive until the file is serialised.
struct TensorSet {
  std::vector<std::string> data;
  std::vector<models::TensorToWrite> tensors;
  template <class T>
  void add(const std::string& name, const char* dtype, std::vector<int64_t> shape, const std::vector<T>& v) {
    data.emplace_back(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    tensors.push_back({name, dtype, std::move(shape), {}});
  }
  std::vector<models::TensorToWrite> views() const {
    std::vector<models::TensorToWrite> out = tensors;
    for (size_t i = 0; i < out.size(); ++i) out[i].data = data[i];
    return out;
  }
};

// [2, n] int64 (PyG's edge_index): row 0 the first of each pair, row 1 the second.
template <class Pair>
std::vector<int64_t> two_rows(const std::vector<Pair>& pairs) {
  std::vector<int64_t> out(2 * pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) out[k] = pairs[k][0], out[pairs.size() + k] = pairs[k][1];
  return out;
}

// The graph's training edges (what the model passes messages over when it is measured) in both
// directions, its test pairs (positives, then negatives), and gnnav's logits for those pairs.
void add_graph_check(TensorSet& set, const models::ModelFile& m, const std::string& graph_path) {
  const dataset::CooccurrenceGraph g = dataset::load_graph(dataset::resolve_graph_path(graph_path));
  if (g.categories != m.vocabulary)
    throw Error(graph_path + ": its categories are not the model's vocabulary (" + std::to_string(g.num_nodes()) +
                " vs " + std::to_string(m.vocabulary.size()) + " categories): the model was trained on another graph");
  std::vector<std::array<uint32_t, 2>> messages;
  for (uint32_t e : g.split.train_edges)
    messages.push_back(g.edges[e]), messages.push_back({g.edges[e][1], g.edges[e][0]});
  std::vector<std::array<int32_t, 2>> pairs;
  for (uint32_t e : g.split.test_edges)
    pairs.push_back({static_cast<int32_t>(g.edges[e][0]), static_cast<int32_t>(g.edges[e][1])});
  for (const auto& [u, v] : g.split.test_negatives) pairs.push_back({static_cast<int32_t>(u), static_cast<int32_t>(v)});
  std::vector<std::array<uint32_t, 2>> undirected;
  for (uint32_t e : g.split.train_edges) undirected.push_back(g.edges[e]);
  const auto mg = models::MessageGraph::from_undirected(static_cast<int32_t>(g.num_nodes()), undirected,
                                                        m.params.config.self_loops);
  const std::vector<double> logits = models::vocabulary_pair_logits(m.params, m.node_features, mg, pairs);
  set.add("edge_index", "I64", {2, static_cast<int64_t>(messages.size())}, two_rows(messages));
  set.add("check.pairs", "I64", {2, static_cast<int64_t>(pairs.size())}, two_rows(pairs));
  set.add("check.logits", "F64", {static_cast<int64_t>(logits.size())}, logits);
}

std::string vocabulary_json(const std::vector<std::string>& names) {
  JsonWriter j(0);
  j.begin_array();
  for (const auto& s : names) j.value(s);
  return j.end_array().str();
}

void run_model_export(const ModelExportArgs& a) {
  if (!a.torch) throw Error("gnnav model export: say which layout to write (--torch, the only one so far)");
  const models::ModelFile m = models::load_model(a.model);
  TensorSet set;
  const std::vector<models::TorchTensor> state = models::torch_state_dict(m.params);
  for (const auto& t : state) set.add(t.name, "F32", t.shape, t.values);
  std::vector<float> x(m.node_features.data(), m.node_features.data() + m.node_features.size());
  if (!x.empty()) set.add("node_features", "F32", {m.node_features.rows(), m.node_features.cols()}, x);
  if (!a.graph.empty()) add_graph_check(set, m, a.graph);
  const std::map<std::string, std::string> meta = {
      {"gnnav_config", m.params.config.to_json()},
      {"gnnav_vocabulary", vocabulary_json(m.vocabulary)},
      {"format",
       "gnnav model export --torch 1: PyTorch Geometric's names and shapes (nn.Linear weights [out, in], GATConv "
       "att_src/att_dst [1, H, F], biases [n]); node_features [N, glove_dim] in vocabulary order; with --graph, "
       "edge_index [2, 2E] (training edges, both directions, no self loops), check.pairs [2, B] (test positives, "
       "then negatives) and check.logits [B], gnnav's link logits for them"}};
  write_file_atomically(a.out, models::serialize_safetensors(set.views(), meta));
  if (!a.quiet)
    std::printf("%s: %zu parameter tensors in PyTorch's layout%s\n", a.out.c_str(), state.size(),
                a.graph.empty() ? "" : ", the graph's messages and gnnav's logits for its test pairs");
}

}  // namespace

void add_model_export_subcommand(CLI::App& model_cmd) {
  auto a = std::make_shared<ModelExportArgs>();
  auto* c =
      model_cmd.add_subcommand("export", "Write a model in another framework's layout (--torch: PyTorch Geometric's)");
  c->add_option("model", a->model, "The .safetensors model")->required();
  c->add_flag("--torch", a->torch, "PyTorch Geometric's parameter names and shapes (load_state_dict(strict=True))");
  c->add_option("--out", a->out, "The .safetensors file to write (atomically)")->required();
  c->add_option("--graph", a->graph,
                "Also the messages of this graph (gnnav graph's directory) and gnnav's logits for its test pairs");
  c->add_flag("-q,--quiet", a->quiet, "No summary line");
  c->callback([a] { run_model_export(*a); });
}

}  // namespace gnnav::cli
