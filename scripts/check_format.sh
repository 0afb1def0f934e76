#!/usr/bin/env bash
# Checks that every C++ source and header follows .clang-format (Google base, 120 columns):
# clang-format --dry-run -Werror prints each difference and fails. The suite runs it
# (format.check); `bash scripts/check_format.sh --fix` rewrites the files in place instead.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
command -v clang-format >/dev/null || { echo "check_format: clang-format is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
if [ -d .git ] && command -v git >/dev/null; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h')
else
  mapfile -t files < <(find common names dataset models runtime serve pipeline scoring train sim eval cli ros tests bench -name '*.cpp' -o -name '*.h')
fi
if [ "${1:-}" = --fix ]; then
  clang-format -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
clang-format --dry-run -Werror "${files[@]}"
echo "check_format: ${#files[@]} files follow .clang-format"
