# Google Benchmark targets (not tests; see docs/benchmarks.md for the commands and results).
find_package(benchmark REQUIRED)
add_executable(gnnav_runtime_bench runtime_bench.cpp)
target_link_libraries(gnnav_runtime_bench PRIVATE gnnav::runtime_core benchmark::benchmark)
gnnav_set_warnings(gnnav_runtime_bench)
