#!/usr/bin/env bash
# The whole test suite (unit, end-to-end and scenario-corpus tests) on the
# build made by scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
