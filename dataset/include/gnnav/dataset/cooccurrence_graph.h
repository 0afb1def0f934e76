#pragma once
// The object co-occurrence graph: one node per category, an undirected edge between two
// categories that are related often enough, the relationship counts behind every edge, and the
// link split that training and evaluation share. This is what `gnnav graph` writes and what
// `gnnav train` reads; see graph_file.h for the byte layout.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::dataset {

// RandomLinkSplit's protocol (PyTorch Geometric), undirected: edges are shuffled and cut into
// train/val/test; val and test each get as many negatives as positives, fixed once, drawn
// uniformly from the pairs that are not edges of the whole graph and not self loops, and
// distinct from each other.
struct LinkSplit {
  double train_fraction = 0.85, val_fraction = 0.05, test_fraction = 0.10;
  uint64_t seed = 0;
  std::vector<uint32_t> train_edges, val_edges, test_edges;            // edge ids, ascending
  std::vector<std::array<uint32_t, 2>> val_negatives, test_negatives;  // (u, v), u < v
};

struct CooccurrenceGraph {
  // Vocabulary, sorted by name (bytewise), so the file does not depend on input order.
  std::vector<std::string> categories;
  std::vector<uint64_t> category_frequency;  // relationship endpoints that named the category
  std::vector<std::string> predicates;       // the predicates counted, sorted
  std::vector<uint8_t> predicate_spatial;    // 1 if in the spatial list

  // Edges, u < v, sorted; edge id = index.
  std::vector<std::array<uint32_t, 2>> edges;
  // Per edge, the relationship count for each predicate: entries [edge_count_begin[e],
  // edge_count_begin[e+1]) of edge_count_predicate / edge_count_value, predicates ascending.
  std::vector<uint64_t> edge_count_begin;
  std::vector<uint32_t> edge_count_predicate;
  std::vector<uint64_t> edge_count_value;
  // Parallel to edge_count_value: how many of those relationships had the edge's u (the smaller
  // id) as their subject ("cup on table" is forward for (cup, table)). Empty when the source of
  // the graph did not record direction (graph files made before it was stored).
  std::vector<uint64_t> edge_count_forward;

  // Symmetric CSR adjacency: neighbours of u are col[row_begin[u] .. row_begin[u+1]),
  // ascending; entry_edge gives the edge id of each entry.
  std::vector<uint64_t> row_begin;
  std::vector<uint32_t> col;
  std::vector<uint32_t> entry_edge;

  LinkSplit split;
  // The build settings as JSON (no paths, no times: the file must not change between runs).
  std::string metadata_json;

  uint32_t num_nodes() const { return static_cast<uint32_t>(categories.size()); }
  uint32_t num_edges() const { return static_cast<uint32_t>(edges.size()); }
  uint32_t degree(uint32_t u) const { return static_cast<uint32_t>(row_begin[u + 1] - row_begin[u]); }
  std::optional<uint32_t> find_category(std::string_view name) const;
  // The edge id between u and v, if any (binary search in u's neighbours).
  std::optional<uint32_t> find_edge(uint32_t u, uint32_t v) const;
  // Sum of the edge's counts over predicates, and its largest single-predicate count.
  uint64_t edge_total(uint32_t e) const;
  uint64_t edge_max(uint32_t e) const;

  // Fills row_begin/col/entry_edge from edges.
  void build_adjacency();
};

}  // namespace gnnav::dataset
