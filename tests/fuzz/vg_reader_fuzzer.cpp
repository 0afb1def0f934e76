// libFuzzer target: any bytes through the Visual Genome reader. It must return or throw
// gnnav::Error; a crash, a hang, a leak or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>

#include "gnnav/common/error.h"
#include "gnnav/dataset/vg_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gnnav::dataset;
  for (bool strict : {false, true}) {
    auto source = memory_byte_source(reinterpret_cast<const char*>(data), size, "fuzz.json");
    RelationshipTable table;
    VgReadOptions options;
    options.strict = strict;
    options.progress = false;
    options.buffer_bytes = 4096;  // small, so refills and growth are exercised too
    try {
      read_vg_relationships(*source, options, table);
    } catch (const gnnav::Error&) {
    }
  }
  return 0;
}
