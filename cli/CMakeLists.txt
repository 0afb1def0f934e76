# The `gnnav` program: one subcommand per job (graph now; train, search, eval, ... later).
find_package(CLI11 REQUIRED)
# The serve protocol as a library of its own: the command, its fuzz target and the soak test
# drive the same code.
add_library(gnnav_serve_protocol STATIC serve_protocol.cpp)
target_include_directories(gnnav_serve_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnnav_serve_protocol PUBLIC gnnav::runtime gnnav::runtime_labels gnnav::runtime_maps gnnav::models gnnav::common)
gnnav_set_warnings(gnnav_serve_protocol)

# The pipeline config reader, a library for the same reason (its fuzz target).
find_package(yaml-cpp REQUIRED)
add_library(gnnav_pipeline_config STATIC pipeline_config.cpp)
target_include_directories(gnnav_pipeline_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnnav_pipeline_config PUBLIC gnnav::common PRIVATE yaml-cpp)
gnnav_set_warnings(gnnav_pipeline_config)

# The embedded default's sample kitchen (eval/data/sample_thor) for `gnnav pipeline`.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
gnnav_embed_file(${_gen}/sample_kitchen_scene.cpp gnnav_sample_kitchen_scene ${PROJECT_SOURCE_DIR}/eval/data/sample_thor/scenes/SampleKitchen.json)
gnnav_embed_file(${_gen}/sample_kitchen_reachable.cpp gnnav_sample_kitchen_reachable ${PROJECT_SOURCE_DIR}/eval/data/sample_thor/reachable/SampleKitchen.json)

add_executable(gnnav main.cpp pipeline_command.cpp ${_gen}/sample_kitchen_scene.cpp ${_gen}/sample_kitchen_reachable.cpp eval_command.cpp goal_command.cpp graph_command.cpp model_command.cpp search_command.cpp serve_command.cpp train_command.cpp)
target_link_libraries(gnnav PRIVATE gnnav::dataset gnnav::models gnnav::train gnnav::runtime gnnav::runtime_labels gnnav::runtime_maps gnnav::eval gnnav::common gnnav_serve_protocol gnnav_pipeline_config CLI11::CLI11)
gnnav_set_warnings(gnnav)
install(TARGETS gnnav RUNTIME DESTINATION bin)
