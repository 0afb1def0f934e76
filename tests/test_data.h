#pragma once
// Where the tests find their inputs: the project's own fixtures, and the real data in
// ../shared/data, which in CI (CI=true) must be there and elsewhere may be missing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace gnnav::testing {

inline std::filesystem::path fixtures() { return std::filesystem::path(GNNAV_SOURCE_DIR) / "tests" / "fixtures"; }

inline std::filesystem::path shared_data() {
  const char* env = std::getenv("GNNAV_SHARED_DATA");
  return env != nullptr && *env ? std::filesystem::path(env) : std::filesystem::path(GNNAV_SHARED_DATA);
}

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace gnnav::testing

// Skips the test outside CI, fails it in CI, when a real data file is missing.
#define GNNAV_REQUIRE_FILE(where)                                                              \
  do {                                                                                         \
    const std::filesystem::path _p = (where);                                                  \
    if (!std::filesystem::exists(_p)) {                                                        \
      if (::gnnav::testing::in_ci()) FAIL() << "CI=true but the real data is missing: " << _p; \
      GTEST_SKIP() << "real data not found (" << _p << "); set GNNAV_SHARED_DATA";             \
    }                                                                                          \
  } while (0)
#define GNNAV_REQUIRE_SHARED(relative) GNNAV_REQUIRE_FILE(::gnnav::testing::shared_data() / (relative))
