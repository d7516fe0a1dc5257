#!/usr/bin/env bash
# Bounded libFuzzer run of the scenario reader (fuzz/fuzz_scenario.cc):
#   bash scripts/fuzz.sh [SECONDS]      (default 60)
# Builds build-fuzz/ with clang (ASan + UBSan + libFuzzer), replays the
# committed crash reproducers in tests/data/fuzz_regressions/, then fuzzes for
# SECONDS from a seed corpus of scenarios/*.yaml, tests/data/bad/*.yaml and
# fuzz/seeds/*.yaml (scenarios followed by --set / --grid override lines).
# A crash, leak, UB report or uncaught exception type fails the script and
# leaves the reproducer in build-fuzz/artifacts/; copy it into
# tests/data/fuzz_regressions/ (replayed by tests/unit/test_fuzz_regressions.cc).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
CXX_CLANG=${CXX_CLANG:-$(command -v clang++-14 || command -v clang++ || true)}
[ -n "$CXX_CLANG" ] || { echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs clang)" >&2; exit 1; }
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))

cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER="$CXX_CLANG" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DNMPC_SIM_FUZZ=ON -DNMPC_SIM_BUILD_TESTS=OFF -DNMPC_SIM_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz --target fuzz_scenario -j"$jobs"

fuzzer=build-fuzz/fuzz/fuzz_scenario
corpus=build-fuzz/corpus
artifacts=build-fuzz/artifacts
mkdir -p "$corpus" "$artifacts"
cp scenarios/*.yaml tests/data/bad/*.yaml fuzz/seeds/*.yaml "$corpus"/
regressions=()
for f in tests/data/fuzz_regressions/*; do
  [ -f "$f" ] && [ "$(basename "$f")" != README.md ] && regressions+=("$f")
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Reproducers first: each must now run clean.
if [ "${#regressions[@]}" -gt 0 ]; then
  echo "fuzz.sh: replaying ${#regressions[@]} reproducer(s) from tests/data/fuzz_regressions/"
  "$fuzzer" -runs=0 "${regressions[@]}" 2>&1 | tail -n 3
fi

echo "fuzz.sh: fuzzing for ${seconds} s"
"$fuzzer" "$corpus" -dict=fuzz/scenario.dict -max_total_time="$seconds" -max_len=4096 \
  -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 \
  > build-fuzz/fuzz.log 2>&1 || {
  status=$?
  tail -n 60 build-fuzz/fuzz.log >&2
  echo "fuzz.sh: the fuzzer found a problem (exit $status); reproducer(s):" >&2
  ls -l "$artifacts" >&2
  exit 1
}
grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb|Done )' build-fuzz/fuzz.log || true
tail -n 2 build-fuzz/fuzz.log
echo "fuzz.sh: no crash in ${seconds} s"
