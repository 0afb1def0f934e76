// libFuzzer target: any bytes as a co-occurrence graph file (header, sections, CRC, then the
// full validation). It must return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/dataset/graph_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    gnnav::dataset::deserialize_graph(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.gnng");
  } catch (const gnnav::Error&) {
  }
  return 0;
}
