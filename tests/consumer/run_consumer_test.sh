#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds tests/consumer against it with
# find_package(gnnav), as a robot stack would, then runs it on the fixture model.
set -euo pipefail
build=$1
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer" "$src/tests/fixtures/models/tiny.safetensors"
echo "consumer: ok (installed headers: $(find "$work/prefix/include" -name '*.h' | wc -l), libraries: $(ls "$work/prefix/lib" | grep -c '\.a$'))"
