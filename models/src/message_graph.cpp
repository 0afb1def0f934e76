#include "gnnav/models/message_graph.h"

#include <algorithm>
#include <stdexcept>

namespace gnnav::models {

MessageGraph MessageGraph::from_undirected(int32_t n, const std::vector<std::array<uint32_t, 2>>& pairs,
                                           bool self_loops) {
  MessageGraph g;
  std::vector<std::array<int32_t, 2>> directed;  // (dst, src)
  directed.reserve(pairs.size() * 2 + (self_loops ? static_cast<size_t>(n) : 0));
  for (const auto& [a, b] : pairs) {
    if (a == b) continue;
    directed.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)});
    directed.push_back({static_cast<int32_t>(b), static_cast<int32_t>(a)});
  }
  if (self_loops)
    for (int32_t i = 0; i < n; ++i) directed.push_back({i, i});
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  g.assign(n, directed);
  return g;
}

void MessageGraph::assign(int32_t n, const std::vector<std::array<int32_t, 2>>& directed, Indices indices) {
  const size_t e = directed.size();
  for (const auto& [d, s] : directed)
    if (d < 0 || d >= n || s < 0 || s >= n) throw std::out_of_range("MessageGraph: node id out of range");
  num_nodes = n;
  // Counting sort by destination: count into dst_begin[d], prefix sums make it the end of d's
  // range, and placing edges backwards leaves it at the beginning (a stable order).
  dst_begin.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& de : directed) ++dst_begin[static_cast<size_t>(de[0])];
  for (int32_t i = 1; i <= n; ++i) dst_begin[i] += dst_begin[i - 1];
  src.resize(e);
  dst.resize(e);
  for (size_t k = e; k-- > 0;) {
    const int32_t slot = --dst_begin[static_cast<size_t>(directed[k][0])];
    dst[static_cast<size_t>(slot)] = directed[k][0];
    src[static_cast<size_t>(slot)] = directed[k][1];
  }
  if (indices == Indices::kForward) {
    src_begin.clear();
    by_src.clear();
    return;
  }
  // The same by source, over the edge ids just laid out.
  src_begin.assign(static_cast<size_t>(n) + 1, 0);
  for (size_t k = 0; k < e; ++k) ++src_begin[static_cast<size_t>(src[k])];
  for (int32_t i = 1; i <= n; ++i) src_begin[i] += src_begin[i - 1];
  by_src.resize(e);
  for (size_t k = e; k-- > 0;)
    by_src[static_cast<size_t>(--src_begin[static_cast<size_t>(src[k])])] = static_cast<int32_t>(k);
}

}  // namespace gnnav::models
