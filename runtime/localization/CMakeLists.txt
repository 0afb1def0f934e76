# gnnav_runtime_localization: the optional localisation component of the runtime (RGB-D
# back-projection and robust multi-view fusion). It is the only runtime part that needs Ceres,
# so robots without it link gnnav::runtime alone. Ceres is PRIVATE: the public header uses
# Eigen only. (The parent adds it with add_subdirectory(localization).)
find_package(Ceres REQUIRED)

gnnav_library(gnnav_runtime_localization runtime_localization src/localization.cpp)
target_link_libraries(gnnav_runtime_localization PUBLIC gnnav::runtime PRIVATE Ceres::ceres)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_localization_tests tests/localization_test.cpp)
  target_link_libraries(gnnav_runtime_localization_tests PRIVATE
    gnnav_runtime_localization GTest::gtest_main)
  gnnav_set_warnings(gnnav_runtime_localization_tests)
  gtest_discover_tests(gnnav_runtime_localization_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endif()
