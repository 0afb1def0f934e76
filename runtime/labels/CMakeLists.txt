# gnnav::runtime_labels: detector labels to model categories (normalisation shared with the
# dataset stage through gnnav_names, aliases, GloVe nearest-category fallback).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/ai2thor_type_aliases.cpp gnnav_ai2thor_type_aliases
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/ai2thor_type_aliases.txt)
gnnav_library(gnnav_runtime_labels runtime_labels src/label_mapper.cpp ${_gen}/ai2thor_type_aliases.cpp)
target_link_libraries(gnnav_runtime_labels PUBLIC gnnav::runtime gnnav::names)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_labels_tests tests/label_mapper_test.cpp)
  target_link_libraries(gnnav_runtime_labels_tests PRIVATE gnnav_test_support gnnav_runtime_labels GTest::gtest_main)
  gnnav_set_warnings(gnnav_runtime_labels_tests)
  gtest_discover_tests(gnnav_runtime_labels_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endif()
