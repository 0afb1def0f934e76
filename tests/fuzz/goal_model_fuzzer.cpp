// libFuzzer target: any bytes through the runtime's goal-parser loader (safetensors structure,
// JSON config and token table, tensor shapes, checksum), then one parse with whatever loaded.
// It must return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/runtime/goal_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    auto parser = gnnav::runtime::GoalParser::from_bytes(std::string_view(reinterpret_cast<const char*>(data), size),
                                                         "fuzz.safetensors");
    parser.parse("Cut the bread with the knife.");
  } catch (const gnnav::Error&) {
  }
  return 0;
}
