// The runtime refuses every corrupted model with a clear error and never reads out of bounds
// (run under the sanitizers and the loader fuzzer too).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::runtime {
namespace {

std::string model_bytes() {
  models::ModelConfig c;
  c.glove_dim = 6;
  c.layers = {{2, 3, true, true}, {1, 4, false, false}};
  c.predictor_hidden = 5;
  models::ModelFile m(c);
  Rng rng(1);
  for (float& v : m.params.values) v = rng.uniform_float() - 0.5f;
  m.vocabulary = {"bed", "countertop", "knife"};
  m.node_features = models::Matrix<float>::Random(3, 6);
  m.calibration = {1.5, -0.25};
  return models::serialize_model(m);
}

std::string error_of(const std::string& bytes) {
  try {
    RuntimeModel::from_bytes(bytes, "m.safetensors");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

uint64_t header_length(const std::string& b) {
  uint64_t n;
  std::memcpy(&n, b.data(), 8);
  return n;
}

TEST(ModelLoading, LoadsThroughTheMemoryMap) {
  const auto path =
      std::filesystem::temp_directory_path() / ("gnnav_model_" + std::to_string(::getpid()) + ".safetensors");
  write_file_atomically(path, model_bytes());
  const RuntimeModel m = RuntimeModel::load(path);
  EXPECT_EQ(m.vocabulary().size(), 3u);
  EXPECT_EQ(m.category("knife"), 2);
  EXPECT_FALSE(m.category("spoon").has_value());
  EXPECT_DOUBLE_EQ(m.file().calibration.a, 1.5);
  EXPECT_EQ(m.config().layers[0].heads, 2);
  std::filesystem::remove(path);
  EXPECT_THROW(RuntimeModel::load(path), Error);
}

TEST(ModelLoading, RefusesTruncatedFiles) {
  const std::string good = model_bytes();
  for (size_t cut : {size_t{0}, size_t{4}, size_t{8}, size_t{40}, static_cast<size_t>(header_length(good) + 8),
                     good.size() / 2, good.size() - 1}) {
    const std::string msg = error_of(good.substr(0, cut));
    EXPECT_FALSE(msg.empty()) << "accepted a file cut at " << cut;
    EXPECT_NE(msg.find("m.safetensors"), std::string::npos) << msg;
  }
}

TEST(ModelLoading, RefusesFlippedBytes) {
  const std::string good = model_bytes();
  const size_t data = 8 + header_length(good);
  for (size_t at : {data, data + 17, good.size() - 1}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x20);
    EXPECT_NE(error_of(bad).find("checksum"), std::string::npos) << "byte " << at;
  }
  // A flip inside the header breaks the JSON or a value, with the byte offset.
  std::string bad = good;
  bad[9] = '#';
  EXPECT_NE(error_of(bad).find("byte 9"), std::string::npos) << error_of(bad);
}

TEST(ModelLoading, RefusesAnotherFormatVersion) {
  std::string bad = model_bytes();
  const std::string key = "\"gnnav_format_version\":\"1\"";
  const size_t at = bad.find(key);
  ASSERT_NE(at, std::string::npos);
  bad[at + key.size() - 2] = '9';
  EXPECT_NE(error_of(bad).find("version 9"), std::string::npos) << error_of(bad);
}

TEST(ModelLoading, RefusesAHeaderThatLiesAboutItsOffsets) {
  const std::string good = model_bytes();
  // Make the first tensor claim more bytes than the data holds: same header length, the digit
  // of its end offset bumped.
  auto lie = [&](const std::string& from, const std::string& to) {
    std::string bad = good;
    const size_t at = bad.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    return bad;
  };
  const std::string shifted = error_of(lie("\"data_offsets\":[0,", "\"data_offsets\":[9,"));
  EXPECT_NE(shifted.find("bytes for a shape"), std::string::npos) << shifted;
  EXPECT_NE(shifted.find("byte "), std::string::npos) << shifted;
  // A header length past the end of the file.
  std::string longer = good;
  const uint64_t huge = good.size();
  std::memcpy(longer.data(), &huge, 8);
  EXPECT_NE(error_of(longer).find("does not fit"), std::string::npos) << error_of(longer);
  // A shape that does not match the config.
  const std::string reshaped = error_of(lie("\"shape\":[6,6]", "\"shape\":[4,9]"));
  EXPECT_NE(reshaped.find("wrong shape"), std::string::npos) << reshaped;
}

// Found by the loader fuzzer: a data offset of 1e72 was converted to uint64 before its range
// was checked (undefined behaviour). Now it is refused like any other bad offset.
TEST(ModelLoading, RefusesOffsetsBeyondAnyFile) {
  const auto path = std::filesystem::path(GNNAV_SOURCE_DIR) / "tests/fixtures/models/fuzz_huge_offset.safetensors";
  try {
    RuntimeModel::load(path);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("byte "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnnav::runtime
