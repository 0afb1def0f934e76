// libFuzzer target: the ROS map_server map reader. The input is the map's YAML text, optionally
// followed by a NUL byte and the bytes of its image (map.pgm); without one, a small valid PGM is
// used, so the fuzzer spends its time in our YAML handling. It must return or throw gnnav::Error.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/runtime/map_io.h"

namespace {

const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("gnnav-ros-map-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void put(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const auto nul = in.find('\0');
  // A 4 x 3 map: free, occupied and unknown pixels.
  static const std::string kPgm =
      std::string("P5\n4 3\n255\n") + std::string("\xfe\x00\xcd\xfe\xfe\xfe\x00\x00\xcd\xcd\xfe\x00", 12);
  put(work_dir() / "map.yaml", in.substr(0, nul));
  put(work_dir() / "map.pgm", nul == std::string_view::npos ? std::string_view(kPgm) : in.substr(nul + 1));
  try {
    const auto grid = gnnav::runtime::load_ros_map(work_dir() / "map.yaml");
    (void)grid.count(gnnav::runtime::CellState::kFree);
  } catch (const gnnav::Error&) {
  }
  return 0;
}
