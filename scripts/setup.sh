#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install the dependencies, build
# (Release) into build/, and run the main job on a shipped scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
scenario=${1:-scenarios/quad_lemniscate_hs.yaml}
[ -f "$scenario" ] || scenario=scenarios/quad_lemniscate_feedforward.yaml
./build/apps/nmpc-sim/nmpc-sim run "$scenario" --force
