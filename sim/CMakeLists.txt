# gnnav_sim: the AI2-THOR simulator the benchmarks and `gnnav search` run the robot in. Input:
# the real scene data (thor/scenes/FloorPlanN.json, thor/reachable/FloorPlanN.json, the
# COS-POMDP detector table); output: a world with an occupancy grid, line of sight and a detector
# (search_world.h, search_episode.h), the episodes and their scoring rule, the known map the
# robot is given (known_map.h), the link ground truth of the floorplans (thor_links.h) and the
# days of moved layouts (home_layouts.h). On the runtime's planning, maps and search parts, so a
# simulated search runs the robot's searcher; never on the benchmarks (eval/) or the trainer.
find_package(simdjson REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
gnnav_library(gnnav_sim sim src/thor_scene.cpp src/thor_links.cpp src/search_world.cpp src/search_episode.cpp
  src/known_map.cpp src/floorplans.cpp src/home_layouts.cpp src/home_world.cpp)
target_link_libraries(gnnav_sim PUBLIC gnnav::common gnnav::runtime_core gnnav::runtime_planning gnnav::runtime_search
  Eigen3::Eigen PRIVATE simdjson::simdjson)
