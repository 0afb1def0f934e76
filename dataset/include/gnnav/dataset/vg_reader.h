#pragma once
// Reads Visual Genome relationships.json in any of its official layouts:
//   v1.0:       {"id": N, "relationships": [{"id", "predicate", "subject": {"id", "name"}, ...}]}
//   v1.2/v1.4:  {"image_id": N, "relationships": [{"relationship_id", "predicate", "synsets",
//                "subject": {"object_id", "name" | "names": [...], "synsets"}, ...}]}
// Keys may come in any order; fields the graph does not use are skipped. Plain .json, .json.gz and
// the official .json.zip are read directly, streaming through a small buffer (see
// JsonArraySplitter), so memory does not grow with the file.
//
// A broken document (not JSON, truncated, invalid UTF-8, bad syntax) stops with gnnav::Error
// giving the byte offset. A well-formed record that cannot be used (a number where a name should
// be, a missing subject, an empty name, ...) is skipped and counted by reason; with
// Options::strict it is an error instead.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gnnav/dataset/byte_source.h"
#include "gnnav/dataset/string_interner.h"

namespace gnnav::dataset {

// Why a record was not used. The names are the keys of summary.json's "skipped.reasons".
enum class SkipReason : uint8_t {
  kImageNotObject,
  kImageWithoutRelationships,
  kRelationshipNotObject,
  kMissingSubject,
  kMissingObject,
  kMissingPredicate,
  kSubjectNotObject,
  kObjectNotObject,
  kSubjectWithoutName,
  kObjectWithoutName,
  kNameNotString,
  kPredicateNotString,
  kEmptyName,
  kEmptyPredicate,
  kCount
};
const char* skip_reason_name(SkipReason r);

struct SkipCounts {
  std::array<uint64_t, static_cast<size_t>(SkipReason::kCount)> by_reason{};
  uint64_t total() const;
  void add(SkipReason r, uint64_t n = 1) { by_reason[static_cast<size_t>(r)] += n; }
  void merge(const SkipCounts& o);
};

// One relationship as read: ids into the table's interners. Synset ids are kNoSynset when the
// record has none (v1.0, or an empty list).
struct RawRelationship {
  static constexpr uint32_t kNoSynset = 0xffffffffu;
  uint32_t subject, object, predicate;
  uint32_t subject_synset, object_synset;
};

// What the readers produce: distinct strings once, relationships as ids, and the counts that go
// into summary.json. Several inputs may be read into one table.
struct RelationshipTable {
  StringInterner names, predicates, synsets;
  std::vector<RawRelationship> rows;
  uint64_t images = 0;
  uint64_t relationships = 0;  // every entry of every "relationships" array, used or skipped
  SkipCounts skipped;

  // Adds another table's rows and counts, re-numbering its strings into this one's.
  void append(const RelationshipTable& other);
};

struct VgReadOptions {
  // Turn every skippable bad record into an error.
  bool strict = false;
  // Show a progress bar with MB/s on a terminal (never when stderr is not a terminal).
  bool progress = true;
  // Initial size of the rolling read buffer; it grows only for a single larger image. 4 MB: the
  // threads parse each 512 kB step as it is read, so a larger buffer buys nothing but the page
  // faults of touching it (16 MB cost a 64 MB file 4% of its time).
  size_t buffer_bytes = size_t{4} << 20;
  // Threads that parse images (0: one per core, at most 4: vg_threads()). The result does not
  // depend on it.
  unsigned threads = 0;
  // Which simdjson front end reads an image. On-Demand (the default) unescapes only the counted
  // strings and checks the rest in place; whatever it does not accept it hands to the DOM
  // parser, so both give the same table (ondemand_image_reader.h). kDom reads every image with
  // the DOM parser: the reference the fast path is tested and benchmarked against.
  enum class JsonParser { kOnDemand, kDom };
  JsonParser parser = JsonParser::kOnDemand;
  // Whether the rows get their synsets (RawRelationship::subject_synset, object_synset). Only
  // the synset category key counts by them; without, the table's synsets stay empty and every
  // row has kNoSynset, which saves interning two strings a relationship (a tenth of the reading).
  bool read_synsets = true;
};

// The threads VgReadOptions::threads asks for: itself, or for 0 one per core, at most 4.
unsigned vg_threads(unsigned requested);

// Appends every relationship of `source` to `table`. Throws gnnav::Error ("FILE: byte N: ...").
void read_vg_relationships(ByteSource& source, const VgReadOptions& options, RelationshipTable& table);

}  // namespace gnnav::dataset
