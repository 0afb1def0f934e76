#pragma once
// Pre-counted relationship tables, tab-separated with a header line:
//   subject  predicate  object  count     (e.g. vg150_train_triplet_counts.tsv)
//   a        b          count             (e.g. vg_thor101_pair_counts.tsv; no predicate)
// The last header column must be "count". Rows must have the header's number of columns and a
// non-negative integer count; anything else is an error naming the line and column.
#include <cstdint>
#include <string>
#include <vector>

#include "gnnav/dataset/string_interner.h"

namespace gnnav::dataset {

struct CountRow {
  uint32_t subject, predicate, object;  // predicate is kNoPredicate in a pair table
  uint64_t count;
};

struct CountTable {
  static constexpr uint32_t kNoPredicate = 0xffffffffu;
  bool has_predicate = false;
  std::vector<std::string> header;
  StringInterner names, predicates;
  std::vector<CountRow> rows;
  uint64_t total_count = 0;
};

CountTable read_count_table(const std::string& path);
CountTable parse_count_table(std::string_view text, const std::string& name);

}  // namespace gnnav::dataset
