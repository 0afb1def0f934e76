#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (a separate build tree) and runs each for a fixed
# budget, seeded with the project's fixtures and, when present, the real data.
# Usage: run_fuzzers.sh BUILD_DIR TARGET[,TARGET...] SECONDS
set -euo pipefail
build=$1 targets=$2 seconds=$3
src=$(cd "$(dirname "$0")/../.." && pwd)
data=${GNNAV_SHARED_DATA:-$src/../shared/data}
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  if [ "${CI:-}" = true ]; then echo "fuzz: clang or libclang-rt-dev missing" >&2; exit 1; fi
  echo "fuzz: skipped (install clang and libclang-rt-14-dev)"; exit 0
fi
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DGNNAV_FUZZ=ON -DGNNAV_BUILD_TESTS=OFF -DGNNAV_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" >"$build.log" 2>&1 \
  || { cat "$build.log"; exit 1; }
for t in ${targets//,/ }; do
  cmake --build "$build" --target "${t}_fuzzer" -j2 >>"$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }
  corpus="$build/corpus/$t"; seeds="$build/seeds/$t"
  mkdir -p "$corpus" "$seeds"
  case $t in
    vg_reader)
      cp "$src"/tests/fixtures/broken/*.json "$seeds"/
      head -c 20000 "$src/dataset/sample/household_relationships.json" >"$seeds/sample_prefix.json"
      [ -f "$data/vg/official_first5/relationships_first5.json" ] && cp "$data/vg/official_first5/relationships_first5.json" "$seeds"/
      [ -f "$data/vg/official_first5/relationships_v1.0_first5.json" ] && cp "$data/vg/official_first5/relationships_v1.0_first5.json" "$seeds"/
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
      cp "$src/tests/fixtures/models/tiny_goal.safetensors" "$seeds"/
      ;;
    pddl)
      # The household domain alone, and with a problem after a NUL byte.
      cp "$src/runtime/tasks/domains/household.pddl" "$seeds/household.pddl"
      { cat "$src/runtime/tasks/domains/household.pddl"; printf '\0'; cat "$src/tests/fuzz/household_problem.pddl"; } >"$seeds/household_with_problem"
      ;;
  esac
  log="$build/$t.log"
  echo "fuzz: $t for ${seconds}s"
  if ! "$build/tests/fuzz/${t}_fuzzer" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$build/$t-" "$corpus" "$seeds" >"$log" 2>&1; then
    tail -60 "$log"; echo "fuzz: $t FAILED (log: $log)"; exit 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t ok, $execs executions in ${seconds}s, corpus $(ls "$corpus" | wc -l) inputs"
done
