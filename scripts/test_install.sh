#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds examples/closed_loop and
# examples/custom_plant against it with find_package(nmpc_sim), and runs
# them (custom_plant registers a compiled plant of its own and runs a
# scenario naming it).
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
cmake -S examples/custom_plant -B "$work/custom" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/custom" -j2 > /dev/null
"$work/custom/custom_plant" "$work/custom_results"
test -f "$work/custom_results/trajectory.csv"
grep -q '"type": "ball_and_beam"' "$work/custom_results/summary.json" || grep -q 'ball_and_beam' "$work/custom_results/scenario.resolved.yaml"
"$work/prefix/bin/nmpc-sim" --version
echo "install: 2 passed, 0 failed"
