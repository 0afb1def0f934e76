// libFuzzer target: any bytes as a `gnnav pipeline` config (yaml-cpp, then our schema and the
// sweep's expansion). It must return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/pipeline/pipeline_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto c =
        gnnav::pipeline::parse_pipeline_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    (void)gnnav::pipeline::expand_sweep(c, 64);
  } catch (const gnnav::Error&) {
  }
  return 0;
}
