#include "gnnav/runtime/context_pool.h"

namespace gnnav::runtime {
namespace {

size_t size_class(int32_t n) {
  size_t k = 0;
  while ((ContextPool::kMinRows << k) < n) ++k;
  return k;
}

}  // namespace

ContextPool::Context& ContextPool::for_size(int32_t rows, int32_t edges) {
  const size_t k = size_class(rows), j = size_class(edges + 1);  // at least one padding message
  if (classes_.size() <= k) classes_.resize(k + 1);
  if (classes_[k].size() <= j) classes_[k].resize(j + 1);
  std::unique_ptr<Context>& slot = classes_[k][j];
  if (!slot) {
    slot = std::make_unique<Context>();
    slot->params = models::bind_parameters(slot->ctx, *parameters_, /*embedding=*/false);
    slot->mark = slot->ctx.mark();
    slot->rows = kMinRows << k;
    slot->edges = kMinRows << j;
  }
  slot->ctx.rewind(slot->mark);
  return *slot;
}

void ContextPool::seal_graph(Context& c, const std::vector<std::array<int32_t, 2>>& directed) {
  c.directed.assign(directed.begin(), directed.end());
  const int32_t dump = c.rows - 1;
  c.directed.resize(static_cast<size_t>(c.edges), {dump, dump});
  c.graph.assign(c.rows, c.directed, models::MessageGraph::Indices::kForward);  // queries run no backward
}

}  // namespace gnnav::runtime
