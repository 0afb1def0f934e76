#!/usr/bin/env bash
# The test command (README, .ci/run): install, build, and run the whole suite with CTest, then
# the same suite under AddressSanitizer and UndefinedBehaviorSanitizer, then every fuzz target
# for its budget. Tests that need ../shared/data fail in CI (CI=true) when it is missing, and
# skip elsewhere. GNNAV_FUZZ_SECONDS sets the budget per fuzz target (60 by default);
# GNNAV_SKIP_SANITIZE=1 runs the plain suite alone (a quick local check, not what CI does).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
echo "== step 1/3: the test suite"
(cd "${GNNAV_BUILD_DIR:-$root/build}" && ctest --output-on-failure -j2 --timeout 1500)
if [ "${GNNAV_SKIP_SANITIZE:-}" = 1 ]; then exit 0; fi
echo "== step 2/3: the test suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/)"
bash "$root/scripts/sanitize.sh"
echo "== step 3/3: every fuzz target for ${GNNAV_FUZZ_SECONDS:-60} s (clang, ASan+UBSan, build-fuzz/)"
bash "$root/tests/fuzz/run_fuzzers.sh" "$root/build-fuzz" all "${GNNAV_FUZZ_SECONDS:-60}"
