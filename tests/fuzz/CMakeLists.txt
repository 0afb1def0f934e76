# Fuzz targets, configured only in the clang build that tests/fuzz/run_fuzzers.sh makes
# (-DGNNAV_FUZZ=ON): the libraries a fuzz target reaches carry coverage counters, and everything
# the address and UB sanitizers (CMakeLists.txt: GNNAV_FUZZ_COVERAGE_FLAGS).
# gnnav_fuzzer(NAME LIBRARY): NAME_fuzzer from NAME_fuzzer.cpp, linked with libFuzzer.
function(gnnav_fuzzer name library)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ${library})
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

gnnav_fuzzer(vg_reader gnnav::dataset)
gnnav_fuzzer(count_table gnnav::dataset)
gnnav_fuzzer(graph_file gnnav::dataset)
gnnav_fuzzer(model_loader gnnav::runtime_core)
gnnav_fuzzer(goal_model gnnav::runtime_core)
gnnav_fuzzer(pddl gnnav::runtime_tasks)
gnnav_fuzzer(ros_map gnnav::runtime_maps)
gnnav_fuzzer(urdf gnnav::runtime_robot)
gnnav_fuzzer(serve_protocol gnnav::serve)
gnnav_fuzzer(pipeline_config gnnav::pipeline)
