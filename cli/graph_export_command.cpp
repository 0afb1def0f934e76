// `gnnav graph export GRAPH --out FILE.safetensors`: the graph and its link split as tensors
// for PyTorch Geometric users (docs/dataset.md).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/models/safetensors.h"

namespace gnnav::cli {
namespace {

struct ExportArgs {
  std::string graph, out;
  bool quiet = false;
};

// [2, n] int64, PyG's edge_index layout: row 0 the sources, row 1 the targets.
std::vector<int64_t> edge_index(const std::vector<std::array<uint32_t, 2>>& pairs, bool both_directions) {
  const size_t n = pairs.size() * (both_directions ? 2 : 1);
  std::vector<int64_t> out(2 * n);
  size_t k = 0;
  for (const auto& [u, v] : pairs) {
    out[k] = u, out[n + k] = v, ++k;
    if (both_directions) out[k] = v, out[n + k] = u, ++k;
  }
  return out;
}

std::vector<std::array<uint32_t, 2>> pairs_of(const dataset::CooccurrenceGraph& g, const std::vector<uint32_t>& ids) {
  std::vector<std::array<uint32_t, 2>> out;
  for (uint32_t e : ids) out.push_back(g.edges[e]);
  return out;
}

std::string bytes_of(const std::vector<int64_t>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(int64_t));
}

void run_export(const ExportArgs& a) {
  const dataset::CooccurrenceGraph g = dataset::load_graph(dataset::resolve_graph_path(a.graph));
  const auto& s = g.split;
  std::vector<std::pair<std::string, std::vector<int64_t>>> tensors = {
      {"edge_index", edge_index(g.edges, true)},
      {"train_pos_edge_index", edge_index(pairs_of(g, s.train_edges), false)},
      {"val_pos_edge_index", edge_index(pairs_of(g, s.val_edges), false)},
      {"val_neg_edge_index", edge_index(s.val_negatives, false)},
      {"test_pos_edge_index", edge_index(pairs_of(g, s.test_edges), false)},
      {"test_neg_edge_index", edge_index(s.test_negatives, false)}};
  std::vector<int64_t> counts;
  for (uint32_t e = 0; e < g.num_edges(); ++e) counts.push_back(static_cast<int64_t>(g.edge_total(e)));
  std::vector<std::string> data;
  std::vector<models::TensorToWrite> out;
  data.reserve(tensors.size() + 1);
  for (const auto& [name, v] : tensors) {
    data.push_back(bytes_of(v));
    out.push_back({name, "I64", {2, static_cast<int64_t>(v.size() / 2)}, data.back()});
  }
  data.push_back(bytes_of(counts));
  out.push_back({"edge_count", "I64", {static_cast<int64_t>(counts.size())}, data.back()});
  std::string names;
  for (const auto& c : g.categories) names += (names.empty() ? "" : "\n") + c;
  const std::map<std::string, std::string> meta = {
      {"categories", names},
      {"num_nodes", std::to_string(g.num_nodes())},
      {"split_seed", std::to_string(s.seed)},
      {"format",
       "gnnav graph export 1: edge_index [2, 2E] both directions (node ids index 'categories', one per line); "
       "*_pos/neg_edge_index [2, n] with u < v (PyG's train_test_split_edges names); edge_count [E] per undirected "
       "edge "
       "(u < v, as train/val/test positives), summed over predicates"}};
  write_file_atomically(a.out, models::serialize_safetensors(out, meta));
  if (!a.quiet)
    std::printf("%s: %u nodes, %u edges (train %zu, val %zu + %zu negatives, test %zu + %zu negatives)\n",
                a.out.c_str(), g.num_nodes(), g.num_edges(), s.train_edges.size(), s.val_edges.size(),
                s.val_negatives.size(), s.test_edges.size(), s.test_negatives.size());
}

}  // namespace

CLI::App* add_graph_export_subcommand(CLI::App& graph_cmd) {
  auto a = std::make_shared<ExportArgs>();
  auto* c = graph_cmd.add_subcommand("export",
                                     "Write a graph and its link split as safetensors tensors for PyTorch Geometric");
  c->add_option("graph", a->graph, "graph.gnng, or the directory gnnav graph wrote")->required();
  c->add_option("--out", a->out, "The .safetensors file to write (atomically)")->required();
  c->add_flag("-q,--quiet", a->quiet, "No summary line");
  c->callback([a] { run_export(*a); });
  return c;
}

}  // namespace gnnav::cli
