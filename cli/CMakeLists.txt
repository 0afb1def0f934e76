# The `gnnav` program: one subcommand per job (graph now; train, search, eval, ... later).
find_package(CLI11 REQUIRED)
add_executable(gnnav main.cpp eval_command.cpp goal_command.cpp graph_command.cpp model_command.cpp search_command.cpp serve_command.cpp train_command.cpp)
target_link_libraries(gnnav PRIVATE gnnav::dataset gnnav::models gnnav::train gnnav::runtime gnnav::runtime_labels gnnav::runtime_maps gnnav::eval gnnav::common CLI11::CLI11)
gnnav_set_warnings(gnnav)
install(TARGETS gnnav RUNTIME DESTINATION bin)
