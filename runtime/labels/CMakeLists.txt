# gnnav::runtime_labels: detector labels to model categories (normalisation shared with the
# dataset stage through gnnav_names, aliases, GloVe nearest-category fallback).
add_library(gnnav_runtime_labels src/label_mapper.cpp)
add_library(gnnav::runtime_labels ALIAS gnnav_runtime_labels)
target_include_directories(gnnav_runtime_labels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_runtime_labels PUBLIC gnnav::runtime gnnav::names)
gnnav_set_warnings(gnnav_runtime_labels)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_labels_tests tests/label_mapper_test.cpp)
  target_link_libraries(gnnav_runtime_labels_tests PRIVATE gnnav_runtime_labels GTest::gtest_main)
  target_compile_definitions(gnnav_runtime_labels_tests PRIVATE GNNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gnnav_set_warnings(gnnav_runtime_labels_tests)
  gtest_discover_tests(gnnav_runtime_labels_tests DISCOVERY_TIMEOUT 60)
endif()
