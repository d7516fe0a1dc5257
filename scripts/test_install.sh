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
# The Ipopt module (lib/nmpc_sim/solvers/ipopt_module.h), installed beside the
# library; the installed nmpc-sim finds it relative to itself (glibc's
# LD_DEBUG=files names what it loads), the example is pointed at it.
module=$(find "$work/prefix" -name libnmpc_sim_ipopt.so)
test -n "$module"
loaded=$(LD_DEBUG=files "$work/prefix/bin/nmpc-sim" validate scenarios/quad_lemniscate_dt.yaml 2>&1)
grep -q "file=$module " <<< "$loaded"
export NMPC_SIM_IPOPT_MODULE=$module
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
