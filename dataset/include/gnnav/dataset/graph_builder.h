#pragma once
// `gnnav graph` as a library call: read the sources, normalise names and predicates, count
// relationships per unordered category pair and predicate, keep the pairs that pass the edge
// rule, split the edges, and describe what happened. Options have documented defaults (the
// paper's settings); the Summary reports every count that summary.json (graph_summary.h) holds.
#include <cstdint>
#include <string>
#include <vector>

#include "gnnav/dataset/cooccurrence_graph.h"
#include "gnnav/dataset/vg_reader.h"
#include "gnnav/names/name_normalizer.h"

namespace gnnav::dataset {

struct GraphBuildOptions {
  // Inputs. With none of them, both embedded sources are used (the embedded default).
  std::vector<std::string> vg_files;     // relationships.json, .json.gz or .json.zip
  std::vector<std::string> count_files;  // TSV tables, see count_table_reader.h
  bool use_embedded_sample = false;      // the household sample (our own synthetic relationships)
  bool use_embedded_vg150 = false;       // real VG facts: VG150 spatial triplet counts (derived, embedded)

  // Name normalisation. Mapping files (a user's own) take precedence over alias lists.
  std::vector<std::string> mapping_files;
  std::vector<std::string> object_alias_files;     // e.g. object_alias.txt (Xu et al.)
  std::vector<std::string> predicate_alias_files;  // e.g. predicate_alias.txt
  std::string vocabulary_file;                     // if set: keep only these categories (one per line)
  // Names the robot will meet that the relationships may never name (its detector's label set,
  // one per line, '#' comments; a .csv file: its first column below the header, without the rows
  // an onlyAfterInteraction column marks True, as AI2-THOR's object_types.csv): each becomes a category after
  // normalisation and merging, even with no relationship at all. Such a category is an isolated node; its word vector
  // still places it, and the support head learns where it stands (desk, dining table: kinds of table) instead of the
  // runtime mapping it onto the nearest name the counts know, where it would tie.
  std::vector<std::string> extra_category_files;
  enum class CategoryKey { kName, kSynset };
  CategoryKey category_key = CategoryKey::kName;  // kSynset: VG's first synset, name if none
  names::NameNormalizerOptions names;
  uint64_t min_category_count = 1;  // drop categories named fewer times than this
  // Merge categories that name the same thing through WordNet (one synset, or a surface and its
  // whole: countertop and counter), keeping the first-named spelling; see category_merge.h.
  bool merge_same_things = false;
  std::string synsets_file;  // VG's object_synsets.json: the senses merge_same_things reads names in

  // Counting and the edge rule.
  std::string predicates = "spatial";  // "spatial", "all" or a file of predicates
  enum class EdgeRule { kAny, kTotal };
  EdgeRule edge_rule = EdgeRule::kAny;  // kAny: some single predicate's count >= min_count
  uint64_t min_count = 4;               // the paper: "more than three times"
  enum class MergePolicy { kMax, kSum };
  MergePolicy merge = MergePolicy::kMax;  // several sources: per (pair, predicate) max or sum

  // The link split stored with the graph.
  double split_train = 0.85, split_val = 0.05, split_test = 0.10;
  uint64_t seed = 0;

  unsigned threads = 0;  // image-parsing threads (0: one per core, at most 4); same result for any
  // A VG source's rows are counted on as many of those threads as have this many rows each
  // (a thread's start costs more than it saves on fewer); same result for any.
  size_t rows_per_counting_thread = size_t{1} << 19;
  bool strict = false;  // bad records are errors instead of being skipped
  VgReadOptions::JsonParser json_parser = VgReadOptions::JsonParser::kOnDemand;  // same result either way
  bool progress = true;                                                          // progress bars on a terminal
};

struct SourceSummary {
  std::string path, kind;  // kind: "vg", "counts", "embedded"
  uint64_t bytes = 0, images = 0, relationships = 0, rows = 0;
  double seconds = 0;
};

struct GraphBuildSummary {
  std::vector<SourceSummary> sources;
  uint64_t images = 0;
  uint64_t relationships = 0;  // VG entries read, plus the counts of count tables
  SkipCounts skipped;          // bad records (see vg_reader.h) and names that clean to ""
  // Valid relationships that are not counted, by reason.
  uint64_t excluded_predicate = 0, excluded_self_pair = 0, excluded_rare = 0, excluded_vocabulary = 0;
  uint64_t counted = 0;  // relationships that went into the pair counts
  uint64_t raw_names = 0, raw_predicates = 0, merged_names = 0;
  uint64_t merged_categories = 0;  // categories renamed by merge_same_things
  double read_seconds = 0, total_seconds = 0;
  uint64_t input_bytes = 0;
};

struct GraphBuildResult {
  CooccurrenceGraph graph;
  GraphBuildSummary summary;
  std::string categories_tsv;  // category, frequency, degree, the raw names merged into it
  std::string predicates_tsv;  // predicate, spatial, count, the raw forms merged into it
};

GraphBuildResult build_cooccurrence_graph(const GraphBuildOptions& options);

// summary.json, what a build did: graph_summary.h.

// The embedded household sample (dataset/sample/), and its alias list.
std::string_view embedded_sample_json();
std::string_view embedded_sample_aliases();
// Spatial triplets of the VG150 train split counted more than three times (dataset/sample/).
std::string_view embedded_vg150_spatial_counts();

}  // namespace gnnav::dataset
