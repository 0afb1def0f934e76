# The map and path-planning part of the on-robot runtime, in two targets:
#   gnnav::runtime_planning (gnnav_runtime_maps_core): the occupancy grid, AI2-THOR reachable
#     grids and the A* planner. Eigen, gnnav::models (its strict JSON reader) and gnnav::common
#     only, through gnnav::runtime, so every robot can link it.
#   gnnav::runtime_maps (gnnav_runtime_maps): ROS map_server maps in and PNG pictures out. The
#     only part that needs OpenCV, which stays PRIVATE (the public header is OpenCV-free).
# (The parent adds this directory with add_subdirectory(maps).)
add_library(gnnav_runtime_maps_core src/occupancy_grid.cpp src/grid_planner.cpp)
add_library(gnnav::runtime_planning ALIAS gnnav_runtime_maps_core)
target_include_directories(gnnav_runtime_maps_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_runtime_maps_core PUBLIC gnnav::runtime)
gnnav_set_warnings(gnnav_runtime_maps_core)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(gnnav_runtime_maps src/map_io.cpp)
add_library(gnnav::runtime_maps ALIAS gnnav_runtime_maps)
target_include_directories(gnnav_runtime_maps PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_runtime_maps PUBLIC gnnav::runtime_planning PRIVATE ${OpenCV_LIBS})
gnnav_set_warnings(gnnav_runtime_maps)

if(GNNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gnnav_runtime_maps_tests tests/grid_planner_test.cpp tests/map_io_test.cpp)
  # The map_io test writes its PGM with OpenCV, so it links OpenCV itself.
  target_link_libraries(gnnav_runtime_maps_tests PRIVATE
    gnnav_runtime_maps_core gnnav_runtime_maps ${OpenCV_LIBS} GTest::gtest_main)
  # FloorPlan1.json is looked up in <repo>/../shared/data unless GNNAV_SHARED_DATA is set.
  target_compile_definitions(gnnav_runtime_maps_tests PRIVATE GNNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gnnav_set_warnings(gnnav_runtime_maps_tests)
  gtest_discover_tests(gnnav_runtime_maps_tests DISCOVERY_TIMEOUT 60)
endif()
