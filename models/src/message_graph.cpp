#include "gnnav/models/message_graph.h"

#include <algorithm>
#include <stdexcept>

namespace gnnav::models {

MessageGraph MessageGraph::from_undirected(int32_t n, const std::vector<std::array<uint32_t, 2>>& pairs, bool self_loops) {
  MessageGraph g;
  g.num_nodes = n;
  std::vector<std::array<int32_t, 2>> directed;  // (dst, src)
  directed.reserve(pairs.size() * 2 + (self_loops ? static_cast<size_t>(n) : 0));
  for (const auto& [a, b] : pairs) {
    if (a == b) continue;
    if (a >= static_cast<uint32_t>(n) || b >= static_cast<uint32_t>(n)) throw std::out_of_range("MessageGraph: node id out of range");
    directed.push_back({static_cast<int32_t>(a), static_cast<int32_t>(b)});
    directed.push_back({static_cast<int32_t>(b), static_cast<int32_t>(a)});
  }
  if (self_loops)
    for (int32_t i = 0; i < n; ++i) directed.push_back({i, i});
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  const size_t e = directed.size();
  g.dst_begin.assign(static_cast<size_t>(n) + 1, 0);
  g.src.resize(e);
  g.dst.resize(e);
  for (size_t k = 0; k < e; ++k) {
    g.dst[k] = directed[k][0];
    g.src[k] = directed[k][1];
    ++g.dst_begin[static_cast<size_t>(directed[k][0]) + 1];
  }
  for (int32_t i = 0; i < n; ++i) g.dst_begin[i + 1] += g.dst_begin[i];
  g.src_begin.assign(static_cast<size_t>(n) + 1, 0);
  for (size_t k = 0; k < e; ++k) ++g.src_begin[static_cast<size_t>(g.src[k]) + 1];
  for (int32_t i = 0; i < n; ++i) g.src_begin[i + 1] += g.src_begin[i];
  g.by_src.resize(e);
  std::vector<int32_t> fill(g.src_begin.begin(), g.src_begin.end() - 1);
  for (size_t k = 0; k < e; ++k) g.by_src[fill[g.src[k]]++] = static_cast<int32_t>(k);
  return g;
}

}  // namespace gnnav::models
