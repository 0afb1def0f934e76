#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds tests/consumer against it with
# find_package(gnnav), as a robot stack would, then runs it on the fixture model.
set -euo pipefail
build=$1
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
extra=()
# The sanitizer tree (scripts/sanitize.sh) builds the consumer as a user's sanitizer build would.
if [ -n "${GNNAV_CONSUMER_CXX:-}" ]; then
  extra+=(-DCMAKE_CXX_COMPILER="$GNNAV_CONSUMER_CXX" -DCMAKE_CXX_FLAGS="${GNNAV_CONSUMER_FLAGS:-}" -DCMAKE_EXE_LINKER_FLAGS="${GNNAV_CONSUMER_FLAGS:-}")
fi
# With the core alone: only Eigen (and OpenMP) may reach the link line, none of the components'
# dependencies. Then with every component, each used once.
for components in core "core;labels;robot;localization;planning;maps;tasks;search"; do
  dir="$work/build-${components%%;*}"
  [ "$components" = core ] || dir="$work/build-all"
  cmake -S "$src/tests/consumer" -B "$dir" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    -DGNNAV_CONSUMER_COMPONENTS="$components" "${extra[@]}" >"$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  cmake --build "$dir" -j2 >>"$dir.log" 2>&1 || { tail -40 "$dir.log"; exit 1; }
  "$dir/consumer" "$src/tests/fixtures/models/tiny.safetensors"
done
# Ceres through its shared library (cmake/GnnavCeres.cmake): the static libceres.a brings
# Eigen functions built for another alignment into the program.
if grep -q 'libceres\.a' "$work/build-all/CMakeFiles/consumer.dir/link.txt"; then
  echo "consumer: the program links the static libceres.a, whose Eigen copies clash with gnnav's" >&2
  exit 1
fi
link="$work/build-core/CMakeFiles/consumer.dir/link.txt"
if grep -Eio 'ceres|opencv|icu|urdf|console_bridge|glog|gflags|cholmod|yaml' "$link"; then
  echo "consumer: the core-only link line names a component's dependency: $(cat "$link")" >&2
  exit 1
fi
# The installed code is built for the portable baseline (GNNAV_ARCH, x86-64-v3 by default): no
# AVX-512 instruction (a zmm register, or an EVEX-only mask register) in any library or program,
# so nothing dies with SIGILL on a robot CPU without it. gnnav has no run-time dispatched kernels,
# so there is nothing to except. A GNNAV_NATIVE tree is allowed anything (its install warns).
if [ "$(sed -n 's/^GNNAV_NATIVE:BOOL=//p' "$build/CMakeCache.txt")" != ON ]; then
  files=$(find "$work/prefix" -type f \( -name '*.a' -o -perm -u+x \) ! -name '*.py' ! -name '*.sh')
  count=$(for f in $files; do objdump -d --no-show-raw-insn "$f" 2>/dev/null; done | grep -cE '%zmm|%k[1-7]' || true)
  if [ "$count" != 0 ]; then
    echo "consumer: $count AVX-512 instructions in the installed code (built for $(sed -n 's/^GNNAV_ARCH:STRING=//p' "$build/CMakeCache.txt")):" >&2
    for f in $files; do objdump -d --no-show-raw-insn "$f" 2>/dev/null | grep -qE '%zmm|%k[1-7]' && echo "  $f" >&2; done
    exit 1
  fi
  echo "consumer: no AVX-512 instruction in $(echo "$files" | wc -w) installed libraries and programs"
else
  echo "consumer: a GNNAV_NATIVE tree, so no instruction-set check (configure -DGNNAV_NATIVE=OFF for a robot's install)"
fi
# The Python module, from the installed prefix alone, where the interpreter's layout puts it (not
# in the sanitizer tree: an instrumented module needs the sanitizer runtime preloaded, which
# python.search does).
pydir=$(sed -n 's/^GNNAV_PYTHON_DIR:STRING=//p' "$build/CMakeCache.txt")
python=$(sed -n 's/^GNNAV_PYTHON_EXECUTABLE:INTERNAL=//p' "$build/CMakeCache.txt")
if [ -z "$pydir" ] || [ -z "$python" ]; then
  echo "consumer: the build has no Python module (GNNAV_PYTHON_DIR, GNNAV_PYTHON_EXECUTABLE)" >&2
  exit 1
fi
case $pydir in /*) echo "consumer: GNNAV_PYTHON_DIR must be relative to the prefix, not $pydir" >&2; exit 1 ;; esac
if [ -z "${GNNAV_CONSUMER_FLAGS:-}" ]; then
  ls "$work/prefix/$pydir"/gnnav*.so >/dev/null || { echo "consumer: the Python module is not in $work/prefix/$pydir" >&2; exit 1; }
  (cd "$work" && env -u PYTHONHOME PYTHONPATH="$work/prefix/$pydir" "$python" -c \
    "import gnnav, sys; assert gnnav.__file__.startswith(sys.argv[1]), gnnav.__file__; m = gnnav.Model(sys.argv[2]); print('python: gnnav', gnnav.__version__, len(m.vocabulary), 'categories')" \
    "$work/prefix" "$src/tests/fixtures/models/tiny.safetensors")
fi
echo "consumer: ok (installed headers: $(find "$work/prefix/include" -name '*.h' | wc -l), libraries: $(ls "$work/prefix/lib" | grep -c '\.a$'))"
