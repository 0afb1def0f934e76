#include "gnnav/dataset/cooccurrence_graph.h"

#include <stdexcept>

#include <algorithm>

namespace gnnav::dataset {

std::optional<uint32_t> CooccurrenceGraph::find_category(std::string_view name) const {
  auto it = std::lower_bound(categories.begin(), categories.end(), name,
                             [](const std::string& a, std::string_view b) { return std::string_view(a) < b; });
  if (it == categories.end() || *it != name) return std::nullopt;
  return static_cast<uint32_t>(it - categories.begin());
}

std::optional<uint32_t> CooccurrenceGraph::find_edge(uint32_t u, uint32_t v) const {
  if (u >= num_nodes() || v >= num_nodes()) return std::nullopt;
  auto b = col.begin() + static_cast<std::ptrdiff_t>(row_begin[u]);
  auto e = col.begin() + static_cast<std::ptrdiff_t>(row_begin[u + 1]);
  auto it = std::lower_bound(b, e, v);
  if (it == e || *it != v) return std::nullopt;
  return entry_edge[static_cast<size_t>(it - col.begin())];
}

uint64_t CooccurrenceGraph::edge_total(uint32_t e) const {
  uint64_t t = 0;
  for (uint64_t k = edge_count_begin[e]; k < edge_count_begin[e + 1]; ++k) t += edge_count_value[k];
  return t;
}

uint64_t CooccurrenceGraph::edge_max(uint32_t e) const {
  uint64_t m = 0;
  for (uint64_t k = edge_count_begin[e]; k < edge_count_begin[e + 1]; ++k) m = std::max(m, edge_count_value[k]);
  return m;
}

void CooccurrenceGraph::build_adjacency() {
  const uint32_t n = num_nodes();
  row_begin.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& [u, v] : edges) {
    // Readers validate their input; this guards graphs built in code (a bad id here would
    // write outside row_begin).
    if (u >= n || v >= n)
      throw std::out_of_range("CooccurrenceGraph::build_adjacency: an edge names a node past num_nodes()");
    ++row_begin[u + 1];
    ++row_begin[v + 1];
  }
  for (uint32_t i = 0; i < n; ++i) row_begin[i + 1] += row_begin[i];
  col.assign(edges.size() * 2, 0);
  entry_edge.assign(edges.size() * 2, 0);
  std::vector<uint64_t> fill(row_begin.begin(), row_begin.end() - 1);
  // Edges are sorted by (u, v), so filling in edge order leaves every row ascending: a row u
  // first receives its smaller neighbours (edges (w, u), w < u, sorted by w) and then its
  // larger ones (edges (u, w), sorted by w).
  for (uint32_t e = 0; e < num_edges(); ++e) {
    const auto [u, v] = edges[e];
    col[fill[v]] = u;
    entry_edge[fill[v]++] = e;
  }
  for (uint32_t e = 0; e < num_edges(); ++e) {
    const auto [u, v] = edges[e];
    col[fill[u]] = v;
    entry_edge[fill[u]++] = e;
  }
}

}  // namespace gnnav::dataset
