# Google Benchmark targets (not tests; see docs/benchmarks.md for the commands and results).
find_package(benchmark REQUIRED)
add_executable(gnnav_runtime_bench runtime_bench.cpp)
target_link_libraries(gnnav_runtime_bench PRIVATE gnnav::runtime_core benchmark::benchmark)
gnnav_set_warnings(gnnav_runtime_bench)

# The predictor's three products alone at the GAT-epoch benchmark's size: the floor under an
# epoch (docs/benchmarks.md, the GAT epoch's goal).
add_executable(gnnav_predictor_floor_bench predictor_floor_bench.cpp)
target_link_libraries(gnnav_predictor_floor_bench PRIVATE gnnav::models gnnav::train benchmark::benchmark)
gnnav_set_warnings(gnnav_predictor_floor_bench)
