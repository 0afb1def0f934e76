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
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release "${extra[@]}" >/dev/null
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer" "$src/tests/fixtures/models/tiny.safetensors"
echo "consumer: ok (installed headers: $(find "$work/prefix/include" -name '*.h' | wc -l), libraries: $(ls "$work/prefix/lib" | grep -c '\.a$'))"
