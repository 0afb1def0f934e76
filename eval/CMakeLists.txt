# gnnav_eval: evaluation on real AI2-THOR scene data (issue 5 builds the simulator and the
# baselines on it); for now the scene reader that `gnnav search` uses.
find_package(simdjson REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(gnnav_eval src/thor_scene.cpp)
add_library(gnnav::eval ALIAS gnnav_eval)
target_include_directories(gnnav_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(gnnav_eval PUBLIC gnnav::common Eigen3::Eigen PRIVATE simdjson::simdjson)
gnnav_set_warnings(gnnav_eval)
