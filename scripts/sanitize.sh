#!/usr/bin/env bash
# The sanitizer step: builds everything with clang, AddressSanitizer, UndefinedBehaviorSanitizer
# and libFuzzer's coverage in build-asan/, and runs the CTest suite there, all but its three
# full-scale reproductions. Any memory error, leak or undefined behaviour aborts the test that
# hit it, so a pass means none happened.
# The same tree then serves the fuzz targets (tests/fuzz/run_fuzzers.sh build-asan ...), so the
# instrumented libraries are built once. No benchmarks in it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GNNAV_SANITIZE_BUILD_DIR:-$root/build-asan}
# A tree configured by an older script (GCC, no fuzz coverage) is configured again.
if [ -f "$build/CMakeCache.txt" ] && ! grep -q '^GNNAV_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then rm -rf "$build"; fi
GNNAV_MODELS_FROM="${GNNAV_BUILD_DIR:-$root/build}" GNNAV_BUILD_DIR="$build" \
  GNNAV_CMAKE_ARGS="-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGNNAV_SANITIZE=ON -DGNNAV_FUZZ=ON -DGNNAV_BUILD_BENCH=OFF" \
  bash "$root/scripts/build.sh"
# GNNAV_SANITIZE_BUILD_ONLY=1 (scripts/test.sh, which compiles this tree behind the plain build
# and suite): the tree alone, no suite.
if [ "${GNNAV_SANITIZE_BUILD_ONLY:-}" = 1 ]; then exit 0; fi
cd "$build"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan_suppressions.txt:print_suppressions=0"
start=$(date +%s)
# The tests labelled `reproduction` (tests/CMakeLists.txt: every README command, the
# embedded-default pipeline, the instruction benchmark's Table 2) rerun whole jobs at full
# scale; their code is under the sanitizers through the smaller tests of the same commands, and
# here they cost some 10 minutes of CI's 40. The plain suite runs them.
ctest --output-on-failure -j2 --timeout 3000 -LE reproduction
echo "sanitize: the suite took $(( $(date +%s) - start )) s"
