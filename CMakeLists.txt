cmake_minimum_required(VERSION 3.25)
project(gnnav VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Zero-shot object search with a large-scale object relationship prior (GNN-Nav)")

# Release unless the user asks otherwise: the dataset stage and the trainer are only useful fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GNNAV_BUILD_TESTS "Build the test suite" ON)
option(GNNAV_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(GNNAV_WERROR "Treat warnings as errors" OFF)
option(GNNAV_NATIVE "Optimise for this machine's CPU (-march=native), a local option; OFF (the default) builds for GNNAV_ARCH, what a robot can install" OFF)
set(GNNAV_ARCH "x86-64-v3" CACHE STRING "The instruction set when GNNAV_NATIVE is off: x86-64-v3 (AVX2, FMA: Haswell and later), x86-64-v2 (SSE4.2), ...")
option(GNNAV_FUZZ "Build the libFuzzer targets (clang only; see tests/fuzz/run_fuzzers.sh)" OFF)
option(GNNAV_ROS "Build the ROS 1 node gnnav_ros when ROS is found (ros/, docs/ros.md)" ON)
option(GNNAV_UNITY_BUILD "Compile each target's sources a few at a time in one unit (CMake's unity build)" ON)
option(GNNAV_SANITIZE "Instrument everything with AddressSanitizer and UndefinedBehaviorSanitizer (the CI sanitizer step, scripts/sanitize.sh)" OFF)

# Most of a translation unit's time here is spent in the same headers (Eigen, CLI11, GoogleTest,
# OpenCV, Ceres); compiled eight sources to a unit, a clean build takes about 40 % less time
# (docs/reliability.md), which is most of what CI spends building its two trees. Helpers in an
# anonymous namespace must therefore have names unique within their target.
set(CMAKE_UNITY_BUILD ${GNNAV_UNITY_BUILD})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GnnavWarnings)
include(GnnavEmbedFile)
include(GnnavLibrary)
include(GnnavCeres)

# The trainer's dense products and the sparse kernels are several times faster with AVX2 and FMA
# than with the x86-64 baseline's SSE2. By default everything is built for x86-64-v3 (GNNAV_ARCH):
# every x86 CPU since 2013 (Haswell, Zen), which includes the 8th-generation Core i5 NUCs of Hello
# Robot's Stretch RE1 and RE2, and no AVX-512, which most robot computers lack (an AVX-512 build
# dies there with SIGILL). The consumer test checks the installed code for AVX-512 instructions.
# The same tree trains the same models on any such CPU, since training's numerics follow the
# vector width. GNNAV_NATIVE=ON (-march=native) is for a workstation that trains: Eigen's GEMM
# then uses what the CPU has (AVX-512 here), its models differ in the last bits, and installing
# that tree warns (docs/runtime.md, "Instruction set").
if(GNNAV_NATIVE)
  add_compile_options(-march=native)
elseif(GNNAV_ARCH)
  add_compile_options(-march=${GNNAV_ARCH})
endif()

# The sanitizer build: any memory error, leak or undefined behaviour aborts the test that hit it
# (-fno-sanitize-recover), so a green sanitizer run means none happened. With GNNAV_FUZZ as well
# (clang, scripts/sanitize.sh), the same instrumented tree carries libFuzzer's coverage, so one
# build serves the sanitizer suite and the fuzz targets.
# It is compiled at -O1, as the sanitizers' authors advise: the build took 459 s against 608 s at
# the Release -O3 on CI's 2 cores, and the suite there ran no slower (the tests' CPU time summed
# to 636 s against 686 s).
if(GNNAV_SANITIZE)
  set(GNNAV_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${GNNAV_SANITIZE_FLAGS} -g1 -O1)
  add_link_options(${GNNAV_SANITIZE_FLAGS})
endif()
# libFuzzer's coverage counters go only into the code a fuzz target can reach (the stages below
# up to runtime/, and the serve protocol and the pipeline config). Training, evaluation and the
# commands never see fuzzed input, and the counters and comparison hooks in their Eigen loops
# made the sanitizer suite some 1.7 times slower.
set(GNNAV_FUZZ_COVERAGE_FLAGS "")
if(GNNAV_FUZZ)
  set(GNNAV_FUZZ_COVERAGE_FLAGS -fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
if(GNNAV_BUILD_TESTS)
  enable_testing()  # before the stages, so components can register their own tests
endif()

get_directory_property(gnnav_compile_options COMPILE_OPTIONS)
add_compile_options(${GNNAV_FUZZ_COVERAGE_FLAGS})
# The parts, each a folder, bottom up (docs/architecture.md draws them):
add_subdirectory(common)    # gnnav::common    JSON, progress lines, atomic output, errors
add_subdirectory(names)     # gnnav::names     names to canonical categories (WordNet)
add_subdirectory(dataset)   # gnnav::dataset   VG relationships.json -> co-occurrence graph
add_subdirectory(models)    # gnnav::models    the GAT once: config, weight file, forward pass
add_subdirectory(runtime)   # gnnav::runtime_* what the robot links (runtime/CMakeLists.txt)
set_directory_properties(PROPERTIES COMPILE_OPTIONS "${gnnav_compile_options}")  # without the coverage
add_subdirectory(serve)     # gnnav::serve     the JSON-lines protocol of `gnnav serve`
add_subdirectory(pipeline)  # gnnav::pipeline  the YAML config of `gnnav pipeline`
add_subdirectory(scoring)   # gnnav::scoring   AUC, AP, Platt calibration, heuristics
add_subdirectory(train)     # gnnav::train     autodiff, the trainers, weight export
add_subdirectory(sim)       # gnnav::sim       the AI2-THOR world, detector, episodes, known map
add_subdirectory(eval)      # gnnav::eval      the benchmarks and the baselines over sim
add_subdirectory(cli)       # the commands (gnnav, gnnav-robot, gnnav-sim, ...)
if(GNNAV_ROS)
  add_subdirectory(ros)
endif()

if(GNNAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GNNAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GNNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(GnnavInstall)
