#!/usr/bin/env bash
# The test command (README, .ci/run): install, build, and run the whole suite with CTest, then
# the same suite under AddressSanitizer and UndefinedBehaviorSanitizer, then every fuzz target
# for its budget from the same instrumented tree. Tests that need ../shared/data fail in CI
# (CI=true) when it is missing, and skip elsewhere. GNNAV_FUZZ_SECONDS sets the budget per fuzz
# target (20 by default); GNNAV_SKIP_SANITIZE=1 runs the plain suite alone (a quick local check,
# not what CI does). Each step prints how long it took.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
step() { echo "== $1 ($(date +%T))"; t0=$SECONDS; }
took() { echo "== $1 took $((SECONDS - t0)) s"; }
step "setup"
bash "$root/scripts/setup.sh" build
took "setup"
# What only the suite needs (python3-torch, rospy, rosmaster) installs while the build runs: on
# a new machine that is a minute or two of unpacking taken off the run.
suite_setup_log=$(mktemp)
bash "$root/scripts/setup.sh" test >"$suite_setup_log" 2>&1 &
suite_setup=$!
# The sanitizer tree compiles from the start, behind everything else: at the idle priority
# (SCHED_IDLE) it gets a core only when the Release build or the suite leaves one free (linking,
# a single-threaded training, a test waiting on a child), and gives it back at once when they
# want it. Step 2 then finds part of it built (a fifth in the CI run of docs/reliability.md).
# GNNAV_SKIP_SANITIZE=1 builds none of it.
asan_log="" asan_build=""
if [ "${GNNAV_SKIP_SANITIZE:-}" != 1 ]; then
  idle=(chrt --idle 0); "${idle[@]}" true 2>/dev/null || idle=(nice -n 19)
  asan_log=$(mktemp)
  # In a process group of its own (set -m), to be stopped as one, but in this session: a new
  # session (setsid) is a new autogroup of the scheduler, which shares the CPU between groups
  # equally whatever the priority inside them, and the idle compile took half the cores.
  set -m
  GNNAV_SANITIZE_BUILD_ONLY=1 "${idle[@]}" bash "$root/scripts/sanitize.sh" >"$asan_log" 2>&1 &
  asan_build=$!
  set +m
  # A failed step ends the run: the background compile ends with it.
  trap 'kill -- -"$asan_build" 2>/dev/null || true; rm -f "$asan_log"' EXIT
fi
step "build (Release, build/)"
bash "$root/scripts/build.sh"
took "the build"
if ! wait "$suite_setup"; then
  cat "$suite_setup_log" >&2
  echo "setup: installing the suite's packages failed (scripts/setup.sh test)" >&2
  exit 1
fi
cat "$suite_setup_log"
rm -f "$suite_setup_log"
step "step 1/3: the test suite"
(cd "${GNNAV_BUILD_DIR:-$root/build}" && ctest --output-on-failure -j2 --timeout 1500)
took "step 1/3"
if [ "${GNNAV_SKIP_SANITIZE:-}" = 1 ]; then exit 0; fi
step "step 2/3: the test suite under AddressSanitizer and UndefinedBehaviorSanitizer (clang, build-asan/)"
# The background compile ends first (with the suite done it has both cores to itself). A compile
# error there is repeated, with the compiler's message, by the build below.
if ! wait "$asan_build"; then echo "sanitize: the background compile of build-asan/ failed:" >&2; fi
grep -E '^(build|sanitize):|error' "$asan_log" || true
rm -f "$asan_log"
bash "$root/scripts/sanitize.sh"
took "step 2/3, with its build"
step "step 3/3: every fuzz target for ${GNNAV_FUZZ_SECONDS:-20} s (the same instrumented tree, build-asan/)"
bash "$root/tests/fuzz/run_fuzzers.sh" "${GNNAV_SANITIZE_BUILD_DIR:-$root/build-asan}" all "${GNNAV_FUZZ_SECONDS:-20}"
took "step 3/3"
echo "== all steps passed in $SECONDS s"
