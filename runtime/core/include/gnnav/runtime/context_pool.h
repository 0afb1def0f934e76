#pragma once
// Execution contexts for the small passes of an incremental query, one per size class. A
// models::PlainContext keeps its matrices between passes only while their shapes repeat, and
// the nodes a query has to encode again vary from a few to the whole scene: one context padded
// to the largest pass would make every pass as slow as the largest. So the rows of a pass are
// padded up to a power of two (at least kMinRows), and each power has its own context, with
// the model's parameters bound once. The messages of a pass are padded the same way, and a
// context belongs to one power of rows and one of messages: a dense corner of the room must not
// make every later pass of its row count as slow as it. After a warm-up a pass allocates nothing.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "gnnav/models/gat_model.h"

namespace gnnav::runtime {

class ContextPool {
 public:
  static constexpr int32_t kMinRows = 8;

  struct Context {
    models::PlainContext<float> ctx;
    models::ParameterVars<int> params;
    size_t mark = 0;                               // slots up to here (the parameters) survive a pass
    int32_t rows = 0;                              // the padded row count of this class
    int32_t edges = 0;                             // the padded message count of this class
    std::vector<std::array<int32_t, 2>> directed;  // (dst, src) of the pass being built
    models::MessageGraph graph;
  };

  explicit ContextPool(const models::ModelParameters& parameters) : parameters_(&parameters) {}
  // The context for a pass over `rows` rows and `edges` messages, rewound to its parameters.
  Context& for_size(int32_t rows, int32_t edges = 0);
  // Copies `directed` (dst, src) into c.directed, padded with self loops of the class's last
  // row (the dump row: no pass reads it) up to the class's message count, and builds c.graph
  // from it. The last row must not be one of the pass's real rows (ask for one more), and
  // `directed` must fit the class (the count for_size was given).
  static void seal_graph(Context& c, const std::vector<std::array<int32_t, 2>>& directed);

 private:
  const models::ModelParameters* parameters_;
  std::vector<std::vector<std::unique_ptr<Context>>> classes_;  // [k][j]: kMinRows << k rows, kMinRows << j messages
};

}  // namespace gnnav::runtime
