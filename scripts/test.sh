#!/usr/bin/env bash
# The test command (README, .ci/run): install, build, and run the whole suite with CTest.
# Tests that need ../shared/data fail in CI (CI=true) when it is missing, and skip elsewhere.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
cd "${GNNAV_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j2 --timeout 900
