# gnnav_runtime_planning: the occupancy grid (AI2-THOR reachable grids, inline grids), the A*
# planner and what a camera at a pose sees (view_geometry.h). Eigen, gnnav::models (its strict
# JSON reader) and gnnav::common only, through the runtime core, so every robot can link it.
gnnav_library(gnnav_runtime_planning runtime_planning src/occupancy_grid.cpp src/grid_planner.cpp src/view_geometry.cpp)
target_link_libraries(gnnav_runtime_planning PUBLIC gnnav::runtime_core)
