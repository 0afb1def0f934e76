# gnnav_eval: the benchmarks over the simulator (gnnav::sim) and the real AI2-THOR data:
# zero-shot link prediction, the prior on its own, object search against the published
# baselines (Random, Greedy-NBV, Target-POMDP, COS-POMDP), days with the home's memory, the
# instruction benchmark and the goal parser's. Input: a model, the scene data, a method list;
# output: a report (JSON, and a Markdown table beside it). It scores with gnnav::scoring and
# never links the trainer.
find_package(simdjson REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # the memory chart
# The reports' read-back schemas, on gnnav::common alone: `gnnav pipeline` reads them too.
gnnav_library(gnnav_eval_reports eval_reports STATIC src/linkpred_report.cpp)
target_link_libraries(gnnav_eval_reports PUBLIC gnnav::common)
gnnav_library(gnnav_eval eval src/linkpred_thor.cpp src/area_priors.cpp src/benchmark_context.cpp
  src/search_agents.cpp src/search_benchmark.cpp src/search_report.cpp src/prior_benchmark.cpp
  src/cell_distances.cpp src/correlation.cpp src/target_belief.cpp src/cos_pomdp_agent.cpp src/greedy_nbv_agent.cpp
  src/thor_tasks.cpp src/task_execution.cpp src/instruction_benchmark.cpp src/goal_benchmark.cpp
  src/memory_benchmark.cpp src/memory_report.cpp src/single_search.cpp src/reliability.cpp)
# The one source that calls Platt scaling and the heuristics (Ceres, CHOLMOD) is a unit of its
# own, out of the unity build's batches (scoring/CMakeLists.txt says why).
set_source_files_properties(src/linkpred_thor.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(gnnav_eval PUBLIC gnnav::sim gnnav::common gnnav::eval_reports gnnav::dataset gnnav::runtime_core
  gnnav::runtime_labels gnnav::runtime_planning gnnav::runtime_search gnnav::runtime_maps gnnav::runtime_tasks Eigen3::Eigen
  PRIVATE gnnav::scoring simdjson::simdjson ${OpenCV_LIBS})
