# gnnav::runtime_search: the searcher the robot runs (searcher.h): the detector profile, the
# robot's map of where things lie and what sees them, the verification of sightings and the
# priors over areas. On the runtime core (the model, the session) and gnnav::runtime_planning
# (the grid, A*, what the camera sees) only, so every robot program can link it.
# (The parent adds this directory with add_subdirectory(search).)
gnnav_library(gnnav_runtime_search runtime_search
  src/area_prior.cpp
  src/detector_profile.cpp
  src/search_map.cpp
  src/searcher.cpp
  src/searcher_setup.cpp
  src/sighting_tracker.cpp)
target_link_libraries(gnnav_runtime_search PUBLIC gnnav::runtime gnnav::runtime_planning)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_search_tests tests/detector_profile_test.cpp tests/sighting_tracker_test.cpp
    tests/search_map_test.cpp tests/searcher_test.cpp)
  target_link_libraries(gnnav_runtime_search_tests PRIVATE gnnav_test_support gnnav_runtime_search GTest::gtest_main)
  gnnav_set_warnings(gnnav_runtime_search_tests)
  gtest_discover_tests(gnnav_runtime_search_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endif()
