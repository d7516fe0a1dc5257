#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds examples/closed_loop
# against it with find_package(nmpc_sim), and runs the example.
# Usage: scripts/test_install.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
test -x "$work/prefix/bin/nmpc-sim"
test -f "$work/prefix/include/nmpc_sim/models/plant.h"
cmake -S examples/closed_loop -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/example" -j2 > /dev/null
"$work/example/closed_loop"
"$work/prefix/bin/nmpc-sim" --version
echo "install: 1 passed, 0 failed"
