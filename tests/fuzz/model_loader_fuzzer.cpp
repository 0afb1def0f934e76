// libFuzzer target: any bytes through the runtime's model loader (safetensors structure, JSON
// header, config, tensors, checksum). It must return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/runtime/runtime_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    gnnav::runtime::RuntimeModel::from_bytes(std::string_view(reinterpret_cast<const char*>(data), size),
                                             "fuzz.safetensors");
  } catch (const gnnav::Error&) {
  }
  return 0;
}
