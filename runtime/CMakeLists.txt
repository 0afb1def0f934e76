# gnnav_runtime: the library the robot links. Its core depends on gnnav_models (Eigen) only,
# never on train/ or dataset/. The optional components (labels, maps, robot description,
# localisation, tasks) live in the subdirectories, each its own target.
gnnav_library(gnnav_runtime runtime
  src/context_pool.cpp
  src/goal_parser.cpp
  src/home_memory.cpp
  src/home_memory_file.cpp
  src/link_predictor.cpp
  src/mapped_file.cpp
  src/runtime_model.cpp
  src/scene_encoder.cpp
  src/scene_graph.cpp
  src/search_session.cpp)
target_link_libraries(gnnav_runtime PUBLIC gnnav::models)

# Optional components, each its own target (the robot links only what it uses).
add_subdirectory(localization)   # gnnav::runtime_localization: RGB-D detections to 3D, fused with Ceres
add_subdirectory(robot)          # gnnav::runtime_robot: base footprint, camera pose, reach from the URDF (urdfdom)
add_subdirectory(labels)         # gnnav::runtime_labels: detector labels to categories (gnnav_names, GloVe)
add_subdirectory(maps)           # gnnav::runtime_planning (grid, A*), gnnav::runtime_maps (ROS maps, PNG; OpenCV)
add_subdirectory(tasks)          # gnnav::runtime_tasks: PDDL, the task planner, the household domain
add_subdirectory(search)         # gnnav::runtime_search: the searcher (areas, viewpoints, verification), on planning
add_subdirectory(python)         # the Python module `gnnav` (pybind11)
