// libFuzzer target: any bytes as a count table (pair or triplet TSV with a header). It must
// return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/dataset/count_table_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    gnnav::dataset::parse_count_table(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.tsv");
  } catch (const gnnav::Error&) {
  }
  return 0;
}
