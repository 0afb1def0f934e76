# gnnav_eval: evaluation on real AI2-THOR scene data: the scene reader (also used by
# `gnnav search`), the link ground truth and the zero-shot link-prediction evaluation.
find_package(simdjson REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # the memory chart
# The reports' read-back schemas, on gnnav::common alone: `gnnav pipeline` reads them too.
gnnav_library(gnnav_eval_reports eval_reports STATIC src/linkpred_report.cpp)
target_link_libraries(gnnav_eval_reports PUBLIC gnnav::common)
gnnav_library(gnnav_eval eval src/thor_scene.cpp src/thor_links.cpp src/linkpred_thor.cpp
  src/search_world.cpp src/search_episode.cpp src/known_map.cpp src/floorplans.cpp src/area_priors.cpp src/benchmark_context.cpp src/search_agents.cpp src/search_benchmark.cpp src/search_report.cpp src/prior_benchmark.cpp
  src/correlation.cpp src/target_belief.cpp src/cos_pomdp_agent.cpp src/greedy_nbv_agent.cpp src/thor_tasks.cpp src/task_execution.cpp src/instruction_benchmark.cpp src/goal_benchmark.cpp
  src/home_layouts.cpp src/memory_benchmark.cpp src/memory_report.cpp)
# The one source that calls the trainer's code (Platt scaling, the heuristics: Ceres, CHOLMOD) is
# a unit of its own, out of the unity build's batches (train/CMakeLists.txt says why).
set_source_files_properties(src/linkpred_thor.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(gnnav_eval PUBLIC gnnav::common gnnav::eval_reports gnnav::dataset gnnav::runtime gnnav::runtime_labels gnnav::runtime_planning gnnav::runtime_search gnnav::runtime_maps gnnav::runtime_tasks Eigen3::Eigen
  PRIVATE gnnav::train simdjson::simdjson ${OpenCV_LIBS})
