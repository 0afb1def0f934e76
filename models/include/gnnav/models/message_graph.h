#pragma once
// The graph a GAT layer passes messages over: for every node i its incoming edges j -> i,
// grouped by destination (CSR), self loops included (GATConv's add_self_loops), plus the same
// edges grouped by source. Forward passes walk the destination index; backward passes, which
// send gradients back to sources, walk the source index, so neither needs atomics and both
// parallelise over rows.
#include <array>
#include <cstdint>
#include <vector>

namespace gnnav::models {

struct MessageGraph {
  int32_t num_nodes = 0;
  // Incoming edges of node i: ids k in [dst_begin[i], dst_begin[i+1]); edge k is src[k] -> dst[k].
  std::vector<int32_t> dst_begin, src, dst;
  // The same edge ids grouped by source: by_src[src_begin[j] .. src_begin[j+1]) leave node j.
  std::vector<int32_t> src_begin, by_src;

  int32_t num_edges() const { return static_cast<int32_t>(src.size()); }

  // Both directions of every undirected pair (u != v), plus a self loop per node.
  static MessageGraph from_undirected(int32_t num_nodes, const std::vector<std::array<uint32_t, 2>>& pairs,
                                      bool self_loops = true);
  // Rebuilds this graph from directed edges (dst, src), kept as given (duplicates stay), by
  // counting sort into the existing storage: no allocation when the sizes fit the capacity
  // (the runtime's query loop). Throws std::out_of_range for a node id outside [0, num_nodes).
  // kForward leaves the source index (src_begin, by_src) empty: a forward pass never reads it,
  // and building it was half of this for the robot's queries. Backward passes need kBoth.
  enum class Indices { kBoth, kForward };
  void assign(int32_t num_nodes, const std::vector<std::array<int32_t, 2>>& directed, Indices indices = Indices::kBoth);
};

}  // namespace gnnav::models
