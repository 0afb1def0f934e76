#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a fixed budget, seeded with the
# project's fixtures and, when present, the real data. BUILD_DIR is the sanitizer step's tree
# (scripts/sanitize.sh configures build-asan with -DGNNAV_FUZZ=ON, so the instrumented libraries
# are already built) or a new directory, which gets a fuzz-only clang tree.
# Usage: run_fuzzers.sh BUILD_DIR TARGET[,TARGET...]|all SECONDS
# Two targets run at a time (GNNAV_FUZZ_JOBS); each one's executions go to BUILD_DIR/TARGET.log
# and a summary to BUILD_DIR/fuzz-summary.json.
set -euo pipefail
build=$1 targets=$2 seconds=$3
all=vg_reader,count_table,graph_file,model_loader,goal_model,pddl,ros_map,urdf,serve_protocol,pipeline_config
[ "$targets" = all ] && targets=$all
jobs=${GNNAV_FUZZ_JOBS:-2}
src=$(cd "$(dirname "$0")/../.." && pwd)
data=${GNNAV_SHARED_DATA:-$src/../shared/data}
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  if [ "${CI:-}" = true ]; then echo "fuzz: clang or libclang-rt-dev missing" >&2; exit 1; fi
  echo "fuzz: skipped (install clang and libclang-rt-14-dev)"; exit 0
fi
# Configured once (a fuzz-only clang tree); rebuilt incrementally after that.
if ! grep -q '^GNNAV_FUZZ:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DGNNAV_FUZZ=ON -DGNNAV_BUILD_TESTS=OFF -DGNNAV_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" >"$build.log" 2>&1 \
  || { cat "$build.log"; exit 1; }
fi
target_args=()
for t in ${targets//,/ }; do target_args+=(--target "${t}_fuzzer"); done
cmake --build "$build" "${target_args[@]}" -j2 >>"$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }
export GNNAV_FUZZ_MODEL="$src/tests/fixtures/models/tiny.safetensors"
# Leaks inside third-party libraries we cannot fix (each entry is explained in the file).
export LSAN_OPTIONS="suppressions=$src/tests/fuzz/lsan_suppressions.txt:print_suppressions=0"

for t in ${targets//,/ }; do
  corpus="$build/corpus/$t"; seeds="$build/seeds/$t"
  mkdir -p "$corpus" "$seeds"
  case $t in
    vg_reader)
      cp "$src"/tests/fixtures/broken/*.json "$seeds"/
      head -c 20000 "$src/dataset/sample/household_relationships.json" >"$seeds/sample_prefix.json"
      [ -f "$data/vg/official_first5/relationships_first5.json" ] && cp "$data/vg/official_first5/relationships_first5.json" "$seeds"/
      [ -f "$data/vg/official_first5/relationships_v1.0_first5.json" ] && cp "$data/vg/official_first5/relationships_v1.0_first5.json" "$seeds"/
      [ -f "$data/vg/vg150_test5k/relationships.json" ] && head -c 60000 "$data/vg/vg150_test5k/relationships.json" >"$seeds/vg150_test5k_prefix.json"
      ;;
    model_loader)
      # Seeds: small valid models written by the test suite's helper, if any were made.
      for m in "$src"/tests/fixtures/models/*.safetensors; do [ -f "$m" ] && cp "$m" "$seeds"/; done
      ;;
    count_table)
      # The real tables' first lines (pairs and triplets), and a header alone.
      [ -f "$data/vg/vg_thor101_pair_counts.tsv" ] && head -50 "$data/vg/vg_thor101_pair_counts.tsv" >"$seeds/pairs.tsv"
      [ -f "$data/vg/vg150_train_triplet_counts.tsv" ] && head -50 "$data/vg/vg150_train_triplet_counts.tsv" >"$seeds/triplets.tsv"
      printf 'a\tb\tcount\nx\ty\t3\n' >"$seeds/tiny.tsv"
      ;;
    graph_file)
      # A real graph file: the embedded sample, as `gnnav graph` writes it (built here if the
      # main build's binary is there).
      for g in "$src"/build/cli/gnnav; do
        [ -x "$g" ] && "$g" graph -q --out "$build/seed_graph" >/dev/null 2>&1 && cp "$build/seed_graph/graph.gnng" "$seeds"/ || true
      done
      ;;
    goal_model)
      cp "$src/tests/fixtures/models/tiny_goal.safetensors" "$src/tests/fixtures/models/tiny_goal_ensemble.safetensors" "$seeds"/
      ;;
    ros_map)
      # A map_server YAML as the docs give it (with the built-in PGM), and with its own PGM.
      printf 'image: map.pgm\nresolution: 0.05\norigin: [-10.0, -5.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n' >"$seeds/map.yaml"
      { printf 'image: map.pgm\nresolution: 0.25\norigin: [0, 0, 0]\n'; printf '\0'; printf 'P5\n2 2\n255\n\0\377\315\0'; } >"$seeds/map_with_pgm"
      ;;
    urdf)
      [ -f "$data/robot/stretch_re2_gripper.urdf" ] && cp "$data/robot/stretch_re2_gripper.urdf" "$seeds"/
      printf '<robot name="r"><link name="base_link"><collision><geometry><box size="0.3 0.3 0.2"/></geometry></collision></link><link name="camera_color_optical_frame"/><joint name="j" type="fixed"><parent link="base_link"/><child link="camera_color_optical_frame"/><origin xyz="0 0 1.2" rpy="0 0.3 0"/></joint></robot>\n' >"$seeds/tiny.urdf"
      ;;
    serve_protocol)
      # The session of docs/serve.md, and bad requests.
      sed -n 's/^> //p' "$src/docs/serve.md" >"$seeds/session.jsonl"
      printf '{"id":1,"op":"start","target":"bed"}\nnot json\n{"op":"observe","detections":[{"label":"bed","position":[0,0,0]}]}\n{"op":"next_area"}\n{"op":"reset"}\n' >"$seeds/bad.jsonl"
      # The searcher on an inline 3 x 2 grid: a table, a start, two frames (one sees a bed).
      printf '{"op":"set_map","grid":{"origin_x":0,"origin_z":0,"resolution":0.25,"width":3,"height":2,"cells":[0,0,0,0,1,0]}}\n{"op":"add_objects","objects":[{"label":"table","position":[0.5,0.4,0.25],"box_min":[0.4,0,0.2],"box_max":[0.6,0.8,0.3],"stationary":true}]}\n{"op":"search_start","target":"bed","options":{"look_cost":2,"max_steps":20},"detector":{"true_positive":0.8,"false_positive":0.01,"range_m":1.5}}\n{"op":"search_step","pose":[0.125,0.125,0]}\n{"op":"search_step","pose":[0.375,0.125,0],"detections":[{"label":"bed","position":[0.6,0.5,0.1]}]}\n' >"$seeds/searcher.jsonl"
      ;;
    pipeline_config)
      cp "$src"/configs/*.yaml "$seeds"/ 2>/dev/null || true
      ;;
    pddl)
      # The household domain alone, and with a problem after a NUL byte.
      cp "$src/runtime/tasks/domains/household.pddl" "$seeds/household.pddl"
      { cat "$src/runtime/tasks/domains/household.pddl"; printf '\0'; cat "$src/tests/fuzz/household_problem.pddl"; } >"$seeds/household_with_problem"
      ;;
  esac
  mkdir -p "$corpus" "$seeds"
done

# Runs one target for its budget; its last line is the verdict.
run_one() {
  local t=$1 log="$build/$1.log" execs
  if ! "$build/tests/fuzz/${t}_fuzzer" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$build/$t-" "$build/corpus/$t" "$build/seeds/$t" >"$log" 2>&1; then
    tail -60 "$log"; echo "fuzz: $t FAILED (log: $log)"; return 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz: $t ok, $execs executions in ${seconds}s, corpus $(ls "$build/corpus/$t" | wc -l) inputs"
  echo "$execs" >"$build/$t.execs"
}

echo "fuzz: ${targets//,/ } for ${seconds}s each, $jobs at a time"
failed=0 running=0
for t in ${targets//,/ }; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || failed=1; running=$((running - 1)); fi
done
while [ "$running" -gt 0 ]; do wait -n || failed=1; running=$((running - 1)); done
{
  echo "{\"seconds_per_target\": $seconds, \"targets\": {"
  sep=""
  for t in ${targets//,/ }; do
    printf '%s  "%s": %s' "$sep" "$t" "$(cat "$build/$t.execs" 2>/dev/null || echo null)"; sep=$',\n'
  done
  printf '\n}}\n'
} >"$build/fuzz-summary.json"
[ "$failed" -eq 0 ] || { echo "fuzz: a target failed" >&2; exit 1; }
echo "fuzz: every target ran its budget with no crash (summary: $build/fuzz-summary.json)"
