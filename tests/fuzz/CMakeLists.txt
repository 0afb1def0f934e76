# Fuzz targets, configured only in the clang build that tests/fuzz/run_fuzzers.sh makes
# (-DGNNAV_FUZZ=ON): every library is instrumented for coverage and address/UB sanitizers.
add_executable(vg_reader_fuzzer vg_reader_fuzzer.cpp)
target_link_libraries(vg_reader_fuzzer PRIVATE gnnav::dataset)
target_link_options(vg_reader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(model_loader_fuzzer model_loader_fuzzer.cpp)
target_link_libraries(model_loader_fuzzer PRIVATE gnnav::runtime)
target_link_options(model_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(goal_model_fuzzer goal_model_fuzzer.cpp)
target_link_libraries(goal_model_fuzzer PRIVATE gnnav::runtime)
target_link_options(goal_model_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(pddl_fuzzer pddl_fuzzer.cpp)
target_link_libraries(pddl_fuzzer PRIVATE gnnav::runtime_tasks)
target_link_options(pddl_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(count_table_fuzzer count_table_fuzzer.cpp)
target_link_libraries(count_table_fuzzer PRIVATE gnnav::dataset)
target_link_options(count_table_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(graph_file_fuzzer graph_file_fuzzer.cpp)
target_link_libraries(graph_file_fuzzer PRIVATE gnnav::dataset)
target_link_options(graph_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
