#!/usr/bin/env bash
# The test command (README, .ci/run): install, build, and run the whole suite with CTest, then
# the same suite under AddressSanitizer and UndefinedBehaviorSanitizer, then every fuzz target
# for its budget from the same instrumented tree. Tests that need ../shared/data fail in CI
# (CI=true) when it is missing, and skip elsewhere. GNNAV_FUZZ_SECONDS sets the budget per fuzz
# target (30 by default); GNNAV_SKIP_SANITIZE=1 runs the plain suite alone (a quick local check,
# not what CI does). Each step prints how long it took.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
step() { echo "== $1 ($(date +%T))"; t0=$SECONDS; }
took() { echo "== $1 took $((SECONDS - t0)) s"; }
step "setup"
bash "$root/scripts/setup.sh"
took "setup"
step "build (Release, build/)"
bash "$root/scripts/build.sh"
took "the build"
step "step 1/3: the test suite"
(cd "${GNNAV_BUILD_DIR:-$root/build}" && ctest --output-on-failure -j2 --timeout 1500)
took "step 1/3"
if [ "${GNNAV_SKIP_SANITIZE:-}" = 1 ]; then exit 0; fi
step "step 2/3: the test suite under AddressSanitizer and UndefinedBehaviorSanitizer (clang, build-asan/)"
bash "$root/scripts/sanitize.sh"
took "step 2/3, with its build"
step "step 3/3: every fuzz target for ${GNNAV_FUZZ_SECONDS:-30} s (the same instrumented tree, build-asan/)"
bash "$root/tests/fuzz/run_fuzzers.sh" "${GNNAV_SANITIZE_BUILD_DIR:-$root/build-asan}" all "${GNNAV_FUZZ_SECONDS:-30}"
took "step 3/3"
echo "== all steps passed in $SECONDS s"
