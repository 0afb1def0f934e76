// libFuzzer target: any bytes through the Visual Genome reader. It must return or throw
// gnnav::Error; a crash, a hang, a leak or a sanitizer report is a bug. It is also a
// differential test of the reader's two JSON front ends: the On-Demand fast path and the DOM
// reference must give the same table, or the same error, for every input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/dataset/vg_reader.h"

namespace {

using namespace gnnav::dataset;

// The table's contents as one string (strings in id order, rows, counts), or the error.
std::string read_as_text(const uint8_t* data, size_t size, bool strict, VgReadOptions::JsonParser parser) {
  auto source = memory_byte_source(reinterpret_cast<const char*>(data), size, "fuzz.json");
  RelationshipTable t;
  VgReadOptions options;
  options.strict = strict;
  options.progress = false;
  options.buffer_bytes = 4096;  // small, so refills and growth are exercised too
  options.threads = 1;
  options.parser = parser;
  try {
    read_vg_relationships(*source, options, t);
  } catch (const gnnav::Error& e) {
    return std::string("error: ") + e.what();
  }
  std::string out = std::to_string(t.images) + " " + std::to_string(t.relationships) + "\n";
  for (const StringInterner* s : {&t.names, &t.predicates, &t.synsets})
    for (uint32_t i = 0; i < s->size(); ++i) out += std::string(s->str(i)) + "#" + std::to_string(s->count(i)) + "\n";
  for (const RawRelationship& r : t.rows)
    for (uint32_t v : {r.subject, r.object, r.predicate, r.subject_synset, r.object_synset})
      out += std::to_string(v) + " ";
  for (uint64_t n : t.skipped.by_reason) out += " " + std::to_string(n);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (bool strict : {false, true}) {
    const std::string fast = read_as_text(data, size, strict, VgReadOptions::JsonParser::kOnDemand);
    const std::string dom = read_as_text(data, size, strict, VgReadOptions::JsonParser::kDom);
    if (fast != dom) std::abort();  // the fast path disagrees with the reference
  }
  return 0;
}
