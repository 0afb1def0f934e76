#pragma once
// summary.json, the description `gnnav graph` writes beside the graph, as one struct shared by
// the writer and every reader: to_json() writes it, from_json() reads it back and throws
// gnnav::Error naming the file and the key when one is missing or of the wrong type, so a
// changed writer cannot silently turn a reader's figures into zeros. docs/dataset.md describes
// the keys.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/dataset/graph_builder.h"
#include "gnnav/dataset/vg_reader.h"

namespace gnnav::dataset {

struct GraphSummary {
  // "excluded": valid relationships that were not counted, by reason.
  struct Excluded {
    uint64_t predicate_not_counted = 0, self_pair = 0, rare_category = 0, out_of_vocabulary = 0;
  };
  struct TopCategory {
    std::string category;
    uint64_t degree = 0;
  };
  struct Degree {
    uint64_t min = 0, max = 0;
    double mean = 0;
    uint64_t median = 0, p90 = 0, isolated = 0;
    std::vector<TopCategory> top;  // the ten most connected, highest degree first
  };
  struct Predicates {
    std::string selection;  // --predicates as given
    uint64_t counted = 0, raw_forms = 0;
  };
  struct Names {
    uint64_t raw = 0, merged_into_other_forms = 0, same_thing_merges = 0;
  };
  struct EdgeRule {
    std::string rule;  // "any" or "total"
    uint64_t min_count = 0;
  };
  struct Split {
    double train = 0, val = 0, test = 0;
    uint64_t seed = 0;
    uint64_t train_edges = 0, val_edges = 0, test_edges = 0, val_negatives = 0, test_negatives = 0;
  };

  uint64_t images = 0, relationships = 0;
  SkipCounts skipped;  // "skipped": {"total", "reasons": {skip_reason_name: count}}
  Excluded excluded;
  uint64_t counted_relationships = 0;
  uint64_t categories = 0, connected_categories = 0, edges = 0;
  double density = 0;  // 2E / n(n-1)
  Degree degree;
  Predicates predicates;
  Names names;
  EdgeRule edge_rule;
  Split split;
  std::vector<SourceSummary> sources;  // a "counts" source has "rows", the others "images"
  uint64_t input_bytes = 0;
  double read_seconds = 0, seconds = 0, read_mb_per_s = 0;
  uint64_t peak_rss_bytes = 0;

  std::string to_json() const;
  // Throws gnnav::Error("FILE: byte N: missing key \"KEY\"", ...) on a key the schema needs.
  static GraphSummary from_json(std::string_view text, const std::string& file_name);
};

// What summary.json says about a build: its counts, and the graph's size and degrees.
GraphSummary summarise_graph_build(const GraphBuildResult& result, const GraphBuildOptions& options, uint64_t peak_rss);

}  // namespace gnnav::dataset
