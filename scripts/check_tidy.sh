#!/usr/bin/env bash
# clang-tidy with the checks of .clang-tidy over every .cc file of lib/ and
# apps/ (and the lib/ and apps/ headers they include), with the compile flags
# of build/compile_commands.json (made by configuring build/, as
# scripts/setup.sh does):
#   bash scripts/check_tidy.sh [BUILD_DIR]
# Fails (exit 1) on any warning. Runs on at most 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
RUN_CLANG_TIDY=${RUN_CLANG_TIDY:-$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)}
CLANG_TIDY=${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || true)}
[ -n "$CLANG_TIDY" ] || { echo "check_tidy.sh: clang-tidy not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
[ -f "$build/compile_commands.json" ] || cmake -S . -B "$build" > /dev/null
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))
# The flags are GCC's: clang does not know some of its warning options.
extra=-extra-arg=-Wno-unknown-warning-option
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
if [ -n "$RUN_CLANG_TIDY" ]; then
  "$RUN_CLANG_TIDY" -p "$build" -clang-tidy-binary "$CLANG_TIDY" -j "$jobs" -quiet "$extra" \
    "$PWD/(lib|apps)/.*\.cc$" > "$log" 2>&1 || status=$?
else
  git ls-files -- lib apps | grep -E '\.cc$' |
    xargs -P "$jobs" -n 4 "$CLANG_TIDY" -p "$build" --quiet "$extra" > "$log" 2>&1 || status=$?
fi
warnings=$(sed "s/\x1b\[[0-9;]*m//g" "$log" | grep -cE '(warning|error): .*\[[a-z]+-[a-zA-Z0-9.-]+(,[^]]*)?\]$' || true)
if [ "$status" -ne 0 ] || [ "$warnings" -gt 0 ]; then
  sed "s/\x1b\[[0-9;]*m//g" "$log" | grep -E -A3 '(warning|error): ' >&2 || tail -n 40 "$log" >&2
  echo "check_tidy.sh: clang-tidy found $warnings problem(s) (exit $status)" >&2
  exit 1
fi
echo "check_tidy.sh: clang-tidy clean on lib/ and apps/"
