# The map and path-planning part of the on-robot runtime, in two targets:
#   gnnav::runtime_planning (gnnav_runtime_maps_core): the occupancy grid, AI2-THOR reachable
#     grids and the A* planner. Eigen, gnnav::models (its strict JSON reader) and gnnav::common
#     only, through gnnav::runtime, so every robot can link it.
#   gnnav::runtime_maps (gnnav_runtime_maps): ROS map_server maps in and PNG pictures out. The
#     only part that needs OpenCV and yaml-cpp, which stay PRIVATE (the public header is free of both).
# (The parent adds this directory with add_subdirectory(maps).)
gnnav_library(gnnav_runtime_maps_core runtime_planning src/occupancy_grid.cpp src/grid_planner.cpp src/view_geometry.cpp)
target_link_libraries(gnnav_runtime_maps_core PUBLIC gnnav::runtime)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)  # the map YAML, read as map_server reads it
gnnav_library(gnnav_runtime_maps runtime_maps src/map_io.cpp src/search_picture.cpp)
target_link_libraries(gnnav_runtime_maps PUBLIC gnnav::runtime_planning PRIVATE ${OpenCV_LIBS} yaml-cpp)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_maps_tests tests/grid_planner_test.cpp tests/map_io_test.cpp tests/search_picture_test.cpp)
  # The map_io test writes its PGM with OpenCV, so it links OpenCV itself.
  target_link_libraries(gnnav_runtime_maps_tests PRIVATE gnnav_test_support
    gnnav_runtime_maps_core gnnav_runtime_maps ${OpenCV_LIBS} GTest::gtest_main)
  gnnav_set_warnings(gnnav_runtime_maps_tests)
  gtest_discover_tests(gnnav_runtime_maps_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endif()
