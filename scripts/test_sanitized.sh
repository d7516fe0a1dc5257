#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (and LeakSanitizer), in build-asan/:
#   bash scripts/test_sanitized.sh [ctest arguments...]
# Any ASan/UBSan/LSan report aborts the test that triggered it, so the suite
# fails. tests/sanitizers/lsan.supp suppresses leaks inside third-party
# libraries only (Ipopt, MUMPS, gfortran runtime); never a frame of ours.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
build_type=${NMPC_SIM_ASAN_BUILD_TYPE:-RelWithDebInfo}

# RelWithDebInfo at -O1 (ASan's recommendation): a faster build than -O2 and
# a suite that runs far faster than at -O0 (the AutoDiff kernels).
cmake -S . -B build-asan -DNMPC_SIM_SANITIZE=ON -DCMAKE_BUILD_TYPE="$build_type" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DNMPC_SIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$jobs"

supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 "$@"
