// libFuzzer target: any bytes as a URDF through the robot description reader (urdfdom's XML
// parse, then our frame lookups, joint chains and footprint). It must return or throw
// gnnav::Error; a description it returns must hold finite numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/runtime/robot_description.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const auto d = gnnav::runtime::parse_robot_description(xml, "fuzz.urdf");
    if (!std::isfinite(d.footprint_radius_m) || d.footprint_radius_m < 0 || !d.camera_in_base.matrix().allFinite()) {
      std::abort();  // a description with NaNs in it is silent garbage
    }
  } catch (const gnnav::Error&) {
  }
  return 0;
}
