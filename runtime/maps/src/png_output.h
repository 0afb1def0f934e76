#pragma once
// Encodes an OpenCV image as PNG and writes it atomically: the one way the map component's
// pictures reach disk. Throws gnnav::Error naming the path if encoding or writing fails.
#include <filesystem>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"

namespace gnnav::runtime {

inline void write_png(const std::filesystem::path& path, const cv::Mat& img) {
  std::vector<unsigned char> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", img, png);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": PNG encoding failed: " + e.what());
  }
  if (!ok) throw Error(path.string() + ": PNG encoding failed");
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace gnnav::runtime
