#!/usr/bin/env bash
# The sanitizer step (issue 7): builds everything with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC, as the main build) in build-asan/ and runs the whole CTest
# suite there. Any memory error, leak or undefined behaviour aborts the test that hit it, so a
# pass means none happened.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GNNAV_SANITIZE_BUILD_DIR:-$root/build-asan}
GNNAV_MODELS_FROM="${GNNAV_BUILD_DIR:-$root/build}" GNNAV_BUILD_DIR="$build" GNNAV_CMAKE_ARGS="-DGNNAV_SANITIZE=ON -DGNNAV_BUILD_BENCH=OFF" bash "$root/scripts/build.sh"
cd "$build"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan_suppressions.txt:print_suppressions=0"
ctest --output-on-failure -j2 --timeout 3000
