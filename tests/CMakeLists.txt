# The test suite: GoogleTest unit tests per stage, and command-line tests that run the real
# `gnnav` binary on broken and real inputs. Tests that need ../shared/data skip with a message
# outside CI and fail loudly in CI (CI=true) when the data is missing.
find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GoogleTest)

set(GNNAV_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The real data (../shared/data)")

add_library(gnnav_test_support INTERFACE)
target_include_directories(gnnav_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gnnav_test_support INTERFACE
  GNNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GNNAV_SHARED_DATA="${GNNAV_SHARED_DATA}")

# WordNet's own C library is the reference our in-memory morphy is checked against.
find_library(WORDNET_LIBRARY NAMES wordnet REQUIRED)
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)

add_executable(gnnav_common_tests common/json_writer_test.cpp common/string_order_test.cpp common/utf8_test.cpp common/rng_lanes_test.cpp common/json_value_test.cpp common/rng_jump_test.cpp
                                  common/key_set_test.cpp)
target_link_libraries(gnnav_common_tests PRIVATE gnnav::common GTest::gtest_main)
gnnav_set_warnings(gnnav_common_tests)
gtest_discover_tests(gnnav_common_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

add_executable(gnnav_names_tests names/name_normalizer_test.cpp names/vocabulary_match_test.cpp
                                 names/named_holder_test.cpp)
# The name normaliser's test uses the dataset's predicate table beside the names.
target_link_libraries(gnnav_names_tests PRIVATE gnnav::names gnnav::dataset gnnav_test_support GTest::gtest_main
  ${WORDNET_LIBRARY})
target_include_directories(gnnav_names_tests SYSTEM PRIVATE ${WORDNET_INCLUDE_DIR})
gnnav_set_warnings(gnnav_names_tests)
gtest_discover_tests(gnnav_names_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

add_executable(gnnav_dataset_tests
  dataset/json_array_splitter_test.cpp
  dataset/vg_reader_test.cpp
  dataset/string_interner_test.cpp
  dataset/graph_build_test.cpp
  dataset/graph_file_test.cpp
  dataset/graph_summary_test.cpp
  dataset/link_split_test.cpp
  dataset/count_table_test.cpp)
target_link_libraries(gnnav_dataset_tests PRIVATE gnnav::dataset gnnav_test_support GTest::gtest_main
  PkgConfig::LIBZIP ZLIB::ZLIB)
gnnav_set_warnings(gnnav_dataset_tests)
gtest_discover_tests(gnnav_dataset_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

add_executable(gnnav_train_tests
  train/attention_kernels_test.cpp
  train/goal_parser_test.cpp
  train/gradient_check_test.cpp
  train/link_loss_test.cpp
  train/support_head_kernel_test.cpp
  train/support_head_test.cpp
  train/slowdown_watch_test.cpp
  train/trainer_test.cpp)
target_link_libraries(gnnav_train_tests PRIVATE gnnav::train gnnav::runtime_core gnnav_test_support GTest::gtest_main)
gnnav_set_warnings(gnnav_train_tests)
# They train on two threads: alone in the plain tree, for the reason given at the command-line
# tests below.
set(train_test_processors 2)
if(GNNAV_SANITIZE)
  set(train_test_processors 1)
endif()
gtest_discover_tests(gnnav_train_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST
                     PROPERTIES PROCESSORS ${train_test_processors})

# gnnav_unit_tests(NAME SOURCES... LIBS ...): a GoogleTest executable of one part, discovered
# test by test.
function(gnnav_unit_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gnnav_test_support GTest::gtest_main)
  gnnav_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endfunction()

gnnav_unit_tests(gnnav_scoring_tests SOURCES scoring/scoring_test.cpp LIBS gnnav::scoring Eigen3::Eigen)
gnnav_unit_tests(gnnav_train_report_tests SOURCES train/train_report_test.cpp LIBS gnnav::train_report)

# runtime/: one executable per part, as the parts are libraries of their own.
# The core's search test trains its own small model, so it links the trainer (the runtime does not).
gnnav_unit_tests(gnnav_runtime_core_tests
  SOURCES runtime/core/home_memory_test.cpp runtime/core/model_loading_test.cpp runtime/core/search_session_test.cpp
  LIBS gnnav::runtime_core gnnav::train)
gnnav_unit_tests(gnnav_runtime_labels_tests SOURCES runtime/labels/label_mapper_test.cpp LIBS gnnav::runtime_labels)
gnnav_unit_tests(gnnav_runtime_planning_tests SOURCES runtime/planning/grid_planner_test.cpp LIBS gnnav::runtime_planning)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
gnnav_unit_tests(gnnav_runtime_maps_tests SOURCES runtime/maps/map_io_test.cpp runtime/maps/search_picture_test.cpp
  LIBS gnnav::runtime_maps ${OpenCV_LIBS})
gnnav_unit_tests(gnnav_runtime_search_tests
  SOURCES runtime/search/detector_profile_test.cpp runtime/search/sighting_tracker_test.cpp
          runtime/search/search_map_test.cpp runtime/search/searcher_test.cpp runtime/search/room_prior_test.cpp
  LIBS gnnav::runtime_search)
gnnav_unit_tests(gnnav_runtime_tasks_tests SOURCES runtime/tasks/pddl_test.cpp LIBS gnnav::runtime_tasks)
if(TARGET gnnav_runtime_robot)
  # The test reads limits straight from urdfdom to check the component independently
  # (its imported targets are found again here, as imported targets are per directory).
  find_package(urdfdom CONFIG QUIET)
  gnnav_unit_tests(gnnav_runtime_robot_tests SOURCES runtime/robot/robot_description_test.cpp
    LIBS gnnav::runtime_robot ${GNNAV_URDFDOM_LIBS})
endif()
if(TARGET gnnav_runtime_localization)
  gnnav_unit_tests(gnnav_runtime_localization_tests SOURCES runtime/localization/localization_test.cpp
    LIBS gnnav::runtime_localization)
endif()

gnnav_unit_tests(gnnav_sim_tests SOURCES sim/thor_links_test.cpp sim/home_world_test.cpp LIBS gnnav::sim)

add_executable(gnnav_eval_tests
  eval/search_sim_test.cpp
  eval/baseline_agents_test.cpp
  eval/area_priors_test.cpp
  eval/searcher_orders_test.cpp
  eval/eval_report_schema_test.cpp)
find_package(simdjson REQUIRED)
target_link_libraries(gnnav_eval_tests PRIVATE gnnav::eval gnnav::sim gnnav_test_support simdjson::simdjson GTest::gtest_main)
gnnav_set_warnings(gnnav_eval_tests)
gtest_discover_tests(gnnav_eval_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The Python module (runtime/python) from Python, with the interpreter it was built for.
if(TARGET gnnav_python)
  add_test(NAME python.search COMMAND ${GNNAV_PYTHON_EXECUTABLE} -m unittest -v test_python_search
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/runtime/python)
  set(python_env "PYTHONPATH=$<TARGET_FILE_DIR:gnnav_python>" "GNNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(GNNAV_SANITIZE)
    # An instrumented extension module needs the sanitizer runtime loaded before the
    # (uninstrumented) interpreter starts; the interpreter's own allocations at exit are not ours.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      set(asan_runtime_name libclang_rt.asan-x86_64.so)
    else()
      set(asan_runtime_name libasan.so)
    endif()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${asan_runtime_name}
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    # libstdc++ too: ASan intercepts __cxa_throw only if the C++ runtime is there when it starts,
    # and the interpreter is a C program (without it, the first C++ exception aborts).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_env "LD_PRELOAD=${asan_runtime}:${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python.search PROPERTIES ENVIRONMENT "${python_env}")
  # What a test elsewhere needs to import the module (tests/cli/test_search_replay.py).
  set(GNNAV_PYTHON_TEST_ENV "${python_env}" CACHE INTERNAL "")
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
# gnnav_cli_test(NAME MODULE TIMEOUT COST [EXTRA_ENV...]): a Python unittest module of tests/cli
# (or one class of it, MODULE.Class) that runs the real gnnav binary, with the environment every
# such test reads. COST is its time in seconds under the sanitizers, roughly: CTest starts the
# costliest tests first, so on a clean clone (no timing history) the long ones do not end up
# running alone at the end of a -j2 run. The heavy modules are split by class for the same reason.
# The interpreter is Python3_EXECUTABLE, or `cli_test_python` where the caller sets it.
function(gnnav_cli_test name module timeout cost)
  if(NOT cli_test_python)
    set(cli_test_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME ${name} COMMAND ${cli_test_python} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  set(env "GNNAV_BIN=$<TARGET_FILE:gnnav>" "GNNAV_SHARED_DATA=${GNNAV_SHARED_DATA}" "GNNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${ARGN})
  if(GNNAV_SANITIZE)
    # tests/cli/cli_support.py: the heavy trainings run a tenth of their epochs there, and
    # everything is still several times slower.
    list(APPEND env "GNNAV_SANITIZED=1")
    math(EXPR timeout "${timeout} * 3")
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${timeout} COST ${cost})
endfunction()
set(vectors "GNNAV_EMBEDDINGS=${CMAKE_BINARY_DIR}/wink-glove-100d.gnnv")
gnnav_cli_test(cli.graph test_graph_cli 600 12)
gnnav_cli_test(cli.train test_train_cli 900 90 ${vectors})
gnnav_cli_test(cli.eval.linkpred test_eval_cli.LinkPredThor 600 20)
gnnav_cli_test(cli.eval.search test_eval_cli.SearchBenchmark 900 100)
gnnav_cli_test(cli.eval.homes test_eval_cli.HomesBenchmark 600 60)
gnnav_cli_test(cli.eval.prior test_eval_cli.PriorBenchmark 600 20)
gnnav_cli_test(cli.eval.memory test_eval_cli.MemoryBenchmark 600 60)
gnnav_cli_test(cli.goal test_goal_cli.Goal 600 60 ${vectors})
gnnav_cli_test(cli.plan test_goal_cli.Plan 600 30 ${vectors})
gnnav_cli_test(cli.instructions test_goal_cli.Instructions.test_table_two_on_the_kitchens 600 200 ${vectors})
gnnav_cli_test(cli.instructions.contract test_goal_cli.Instructions.test_the_contract_commands_use_the_builds_models 600 80 ${vectors})
gnnav_cli_test(cli.serve test_serve_cli 300 8)
gnnav_cli_test(cli.prior test_prior_cli 300 10 ${GNNAV_PYTHON_TEST_ENV})
# One episode of the evaluation's agent replayed through the Python module and serve.
gnnav_cli_test(cli.search.replay test_search_replay 300 10 ${GNNAV_PYTHON_TEST_ENV} ${vectors})
gnnav_cli_test(cli.crash_safety test_crash_safety 1200 120 ${vectors})
gnnav_cli_test(cli.pipeline.sample test_pipeline_cli.EmbeddedDefault 900 180 ${vectors})
gnnav_cli_test(cli.pipeline.sweeps test_pipeline_cli.Sweeps 900 60 ${vectors})
gnnav_cli_test(cli.pipeline.real test_pipeline_cli.RealData 900 60 ${vectors})
gnnav_cli_test(cli.search test_search_cli 600 140)
gnnav_cli_test(cli.programs test_programs_cli 120 3)
gnnav_cli_test(cli.readme test_readme_cli 1500 150)
# PyTorch reads `gnnav model export --torch`: with Debian's interpreter, which has python3-torch
# (scripts/setup.sh), whichever python3 comes first on PATH.
find_program(GNNAV_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(cli_test_python ${GNNAV_DEBIAN_PYTHON3})
gnnav_cli_test(cli.model.torch test_torch_export 300 10)
# gnnav_ros with a real rosmaster (ros/, docs/ros.md). Without the node (no ROS at configure
# time) the test is still there: it skips, or fails in CI.
set(ros_env "GNNAV_ROS_NODE=" "PYTHONPATH=")
if(TARGET gnnav_ros)
  set(ros_env "GNNAV_ROS_NODE=$<TARGET_FILE:gnnav_ros>" "PYTHONPATH=${GNNAV_ROS_PYTHONPATH}")
endif()
gnnav_cli_test(ros.node test_ros_node 300 15 ${ros_env})
unset(cli_test_python)

# Three tests reproduce whole jobs at full scale: every README command, the embedded-default
# pipeline and the instruction benchmark's Table 2. The sanitizer step leaves them out
# (scripts/sanitize.sh runs `ctest -LE reproduction`), as they took some 10 of CI's 40 minutes
# there; the code they run is under the sanitizers through the smaller tests of the same
# commands (cli.pipeline.sweeps and cli.pipeline.real run the pipeline, cli.plan and
# cli.instructions.contract the planner and `eval instructions`, cli.train, cli.goal and
# cli.eval.* the rest).
set_tests_properties(cli.readme cli.pipeline.sample cli.instructions PROPERTIES LABELS reproduction)

# The tests that train (a link model or a goal parser) run OpenMP and Eigen on two threads, as
# the trainers do by default, and the evaluations run a pool of one worker per core. Beside
# another test on CI's 2 cores, every parallel region of a training waits for a thread the
# scheduler has put aside, and its spinning threads slow the other test as well: `cli.goal` took
# 242 s in a -j2 CI run, 26 s alone, and `cli.train` 240 s against 27 s. CTest runs these alone
# (PROCESSORS 2, as many as CI has), and the single-threaded rest two at a time: the suite took
# 332 s against 712 s. Not in the sanitizer tree, where the trainings run a tenth of their epochs
# and the instrumented single-threaded code dominates: there it made the suite longer.
if(NOT GNNAV_SANITIZE)
  set_tests_properties(cli.goal cli.train cli.plan cli.instructions cli.instructions.contract cli.readme cli.search
                       cli.crash_safety cli.pipeline.sample cli.pipeline.sweeps cli.pipeline.real cli.eval.search
                       cli.eval.linkpred cli.eval.memory PROPERTIES PROCESSORS 2)
endif()

# The libFuzzer targets are not part of this suite: CI runs them in their own step, for a
# fixed budget each, in their own clang tree (scripts/test.sh, tests/fuzz/run_fuzzers.sh).

# The C++ sources follow .clang-format (scripts/check_format.sh).
add_test(NAME format.check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(format.check PROPERTIES TIMEOUT 120 COST 5)
# No function of the product's code is over 100 lines (scripts/check_function_length.sh).
add_test(NAME style.function_length COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_function_length.sh)
set_tests_properties(style.function_length PROPERTIES TIMEOUT 60 COST 1)

# find_package(gnnav) from an installed tree, as a robot stack builds against it.
add_test(NAME install.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${CMAKE_BINARY_DIR})
set(consumer_env "")
if(GNNAV_SANITIZE)
  # The installed libraries are instrumented; the consumer is built by the same compiler and
  # linked with the same sanitizer runtimes, as a user's sanitizer build would be.
  string(JOIN " " sanitize_flags ${GNNAV_SANITIZE_FLAGS})
  set(consumer_env "GNNAV_CONSUMER_CXX=${CMAKE_CXX_COMPILER}" "GNNAV_CONSUMER_FLAGS=${sanitize_flags}")
endif()
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600 COST 17 ENVIRONMENT "${consumer_env}")

# The soak test of `gnnav serve`: 1,000,000 mixed requests, every one answered, memory flat,
# latency reported (build/serve_soak.json; the figures are in docs/reliability.md). Under the
# sanitizers 400,000: past the 200,000-request warm-up, that is still 200,000 for a leak or a growing
# heap to show, in a minute rather than the two and a half the million took there.
set(soak_requests 1000000)
if(GNNAV_SANITIZE)
  set(soak_requests 400000)
endif()
add_executable(serve_soak serve/serve_soak.cpp)
gnnav_set_warnings(serve_soak)
add_test(NAME serve.soak COMMAND serve_soak $<TARGET_FILE:gnnav> ${PROJECT_SOURCE_DIR}/tests/fixtures/models/tiny.safetensors
         --requests ${soak_requests} --report ${CMAKE_BINARY_DIR}/serve_soak.json)
set_tests_properties(serve.soak PROPERTIES TIMEOUT 1500 COST 110)
