# runtime/: what the robot links, one library per part (the installed package's components have
# the same names; cmake/GnnavInstall.cmake). The arrows point at what each part builds on:
#   core          gnnav::runtime_core          model, scene graph, ranking, goal parser, memory  -> models
#   labels        gnnav::runtime_labels        detector labels to categories (names, GloVe)      -> core, names
#   planning      gnnav::runtime_planning      occupancy grid, A*, what a camera sees            -> core
#   maps          gnnav::runtime_maps          ROS maps in, PNG pictures out (OpenCV)            -> planning
#   search        gnnav::runtime_search        the searcher: areas, viewpoints, verification     -> core, planning
#   tasks         gnnav::runtime_tasks         PDDL, the task planner, the household domain      -> core
#   robot         gnnav::runtime_robot         base, camera and reach from the URDF (urdfdom)    -> core
#   localization  gnnav::runtime_localization  RGB-D detections to 3D, fused with Ceres          -> core
#   python        the Python module `gnnav` (pybind11) over core, labels, maps and search
add_subdirectory(core)
add_subdirectory(labels)
add_subdirectory(planning)
add_subdirectory(maps)
add_subdirectory(search)
add_subdirectory(tasks)
add_subdirectory(robot)
add_subdirectory(localization)
add_subdirectory(python)
