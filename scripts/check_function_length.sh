#!/usr/bin/env bash
# Fails when a function in the product's code (every part's folder: common, names, dataset,
# models, runtime, serve, pipeline, scoring, train, sim, eval, cli, ros) is over GNNAV_MAX_FUNCTION_LINES lines (100 by default), counted by Universal
# Ctags from the line of its name to the line of its closing brace; lambdas count inside the
# function that holds them. Tests and benchmarks are left out: a test's length is its data. The
# suite runs it (style.function_length); setup.sh installs universal-ctags.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
limit=${GNNAV_MAX_FUNCTION_LINES:-100}
command -v ctags >/dev/null || { echo "check_function_length: ctags is not installed (scripts/setup.sh installs universal-ctags)" >&2; exit 1; }
ctags --version | grep -q 'Universal Ctags' || { echo "check_function_length: ctags is not Universal Ctags" >&2; exit 1; }
dirs=(common names dataset models runtime serve pipeline scoring train sim eval cli ros)
report=$(ctags -R --languages=C++ --kinds-C++=f --fields=+ne -x --_xformat='%{end} %{line} %{input} %{name}' "${dirs[@]}" |
  awk -v limit="$limit" '$1 != "" && $1 - $2 + 1 > limit { printf "%5d lines  %s:%d  %s\n", $1 - $2 + 1, $3, $2, $4 }' | sort -rn)
count=$(ctags -R --languages=C++ --kinds-C++=f --fields=+ne -x --_xformat='%{name}' "${dirs[@]}" | wc -l)
if [ -n "$report" ]; then
  echo "check_function_length: functions over $limit lines:"
  echo "$report"
  exit 1
fi
echo "check_function_length: all $count functions in ${dirs[*]} are at most $limit lines"
