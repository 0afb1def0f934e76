# gnnav_eval: evaluation on real AI2-THOR scene data (issue 5 builds the simulator and the
# baselines on it); for now the scene reader that `gnnav search` uses.
find_package(simdjson REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
gnnav_library(gnnav_eval eval src/thor_scene.cpp)
target_link_libraries(gnnav_eval PUBLIC gnnav::common Eigen3::Eigen PRIVATE simdjson::simdjson)
