# gnnav::runtime_tasks: symbolic task planning on the robot: the PDDL subset household domains
# use, an optimal (breadth-first) planner, and the project's household domain (embedded).
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/household_domain.cpp gnnav_household_domain ${CMAKE_CURRENT_SOURCE_DIR}/domains/household.pddl)
gnnav_library(gnnav_runtime_tasks runtime_tasks src/pddl.cpp src/pddl_state.cpp src/task_planner.cpp src/household.cpp ${_gen}/household_domain.cpp)
target_link_libraries(gnnav_runtime_tasks PUBLIC gnnav::common)
