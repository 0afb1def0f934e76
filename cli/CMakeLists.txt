# cli/: the commands and nothing else. The `gnnav` dispatcher runs one program per group of
# commands (command_table.h); each program links only the libraries its commands use.
find_package(CLI11 REQUIRED)
# The embedded default's sample kitchen (sim/data/sample_thor) for `gnnav pipeline`.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/sample_kitchen_scene.cpp gnnav_sample_kitchen_scene ${PROJECT_SOURCE_DIR}/sim/data/sample_thor/scenes/SampleKitchen.json)
gnnav_embed_file(${_gen}/sample_kitchen_reachable.cpp gnnav_sample_kitchen_reachable ${PROJECT_SOURCE_DIR}/sim/data/sample_thor/reachable/SampleKitchen.json)

# The programs (command_table.h): each links only the stages its commands need, and
# --as-needed keeps a shared library out of a program that calls nothing in it, so the
# robot-side commands never load the trainer's Ceres, SuiteSparse or OpenCV curves.
add_library(gnnav_cli_main STATIC command_main.cpp)
target_link_libraries(gnnav_cli_main PUBLIC gnnav::common CLI11::CLI11)
gnnav_set_warnings(gnnav_cli_main)
# gnnav_program(NAME COMMANDS SOURCES... LIBS ...): the program NAME with the add_*_command list.
function(gnnav_program name commands)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} programs.cpp ${P_SOURCES})
  target_compile_definitions(${name} PRIVATE "GNNAV_COMMANDS=${commands}")
  target_link_libraries(${name} PRIVATE gnnav_cli_main ${P_LIBS})
  target_link_options(${name} PRIVATE -Wl,--as-needed)
  gnnav_set_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/gnnav)
endfunction()
include(GNUInstallDirs)
gnnav_program(gnnav-data "add_graph_command" SOURCES graph_command.cpp graph_export_command.cpp LIBS gnnav::dataset gnnav::models)
gnnav_program(gnnav-learn "add_train_command,add_model_command,add_goal_train_command"
  SOURCES train_command.cpp model_command.cpp model_export_command.cpp goal_train_command.cpp
  LIBS gnnav::train gnnav::train_report gnnav::models gnnav::dataset gnnav::runtime_core gnnav::eval)
# The robot's program: the runtime and the searcher, never the simulator (no gnnav::eval).
gnnav_program(gnnav-robot "add_serve_command,add_memory_command,add_prior_command"
  SOURCES serve_command.cpp memory_command.cpp prior_command.cpp
  LIBS gnnav::serve gnnav::runtime_core gnnav::runtime_labels gnnav::runtime_maps gnnav::runtime_search)
# The simulator's commands: one search, goals and plans in an AI2-THOR floorplan.
gnnav_program(gnnav-sim "add_search_command,add_goal_command,add_plan_command"
  SOURCES search_command.cpp goal_command.cpp searcher_options.cpp
  LIBS gnnav::runtime_core gnnav::runtime_labels gnnav::runtime_maps gnnav::runtime_tasks gnnav::runtime_search gnnav::sim gnnav::eval)
gnnav_program(gnnav-eval "add_eval_command" SOURCES eval_command.cpp eval_memory_command.cpp searcher_options.cpp
  LIBS gnnav::eval gnnav::sim gnnav::dataset gnnav::runtime_core gnnav::runtime_labels)
gnnav_program(gnnav-pipeline "add_pipeline_command"
  SOURCES pipeline_command.cpp ${_gen}/sample_kitchen_scene.cpp ${_gen}/sample_kitchen_reachable.cpp
  LIBS gnnav::pipeline gnnav::train_report gnnav::eval_reports gnnav::dataset gnnav::runtime_core gnnav::models)

# The dispatcher: no library at all, so `gnnav --help` is instant; it runs the programs above.
add_executable(gnnav main.cpp)
target_include_directories(gnnav PRIVATE ${GNNAV_GENERATED_INCLUDE})  # the version, and no library
gnnav_set_warnings(gnnav)
add_dependencies(gnnav gnnav-data gnnav-learn gnnav-robot gnnav-sim gnnav-eval gnnav-pipeline)
install(TARGETS gnnav RUNTIME DESTINATION bin)
