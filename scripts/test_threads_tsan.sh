#!/usr/bin/env bash
# The thread tests under ThreadSanitizer, in build-tsan/:
#   bash scripts/test_threads_tsan.sh
# Builds the test binary and nmpc-sim with -fsanitize=thread and runs the
# tests tagged [threads]: IntervalWorkers' hand-off, the transcriptions'
# values for 1, 2 and 3 threads, and the quadcopter closed loops with
# controller.threads 1 and 2 (the e2e test drives this build's nmpc-sim).
# Any data race or lock-order report fails the run (halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DNMPC_SIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-tsan -j"$jobs" --target nmpc_sim_tests nmpc-sim
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
build-tsan/tests/nmpc_sim_tests "[threads]"
