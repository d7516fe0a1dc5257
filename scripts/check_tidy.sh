#!/usr/bin/env bash
# clang-tidy with the checks of .clang-tidy over every .cc file of lib/ and
# apps/ (and the lib/ and apps/ headers they include), with the compile flags
# of build/compile_commands.json (made by configuring build/, as
# scripts/setup.sh does):
#   bash scripts/check_tidy.sh [BUILD_DIR [REGEX]]
# REGEX (grep -E, on paths like lib/nmpc_sim/runner/sweep.cc) checks only
# the matching files, for a quick look while fixing; CI checks them all.
# Fails (exit 1) on any warning. Runs on at most 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
only=${2:-}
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
files=$(git ls-files -- lib apps | grep -E '\.cc$' | grep -E -- "${only:-.}" | sort || true)
[ -n "$files" ] || { echo "check_tidy.sh: no .cc file of lib/ or apps/ matches '$only'" >&2; exit 1; }
# Every one of them must be in the compilation database (else it would go unchecked).
missing=$(comm -23 <(echo "$files") <(python3 -c '
import json, os, sys
for e in json.load(open(sys.argv[1])):
    print(os.path.relpath(os.path.join(e["directory"], e["file"]), sys.argv[2]))
' "$build/compile_commands.json" "$PWD" | sort -u))
if [ -n "$missing" ]; then
  echo "check_tidy.sh: not in $build/compile_commands.json (reconfigure $build):" $missing >&2
  exit 1
fi
if [ -n "$RUN_CLANG_TIDY" ]; then
  # One anchored (Python) regex per file: its absolute path, escaped.
  mapfile -t patterns < <(echo "$files" | python3 -c '
import os, re, sys
for f in sys.stdin.read().split():
    print("^" + re.escape(os.path.join(os.getcwd(), f)) + "$")
')
  "$RUN_CLANG_TIDY" -p "$build" -clang-tidy-binary "$CLANG_TIDY" -j "$jobs" -quiet "$extra" \
    "${patterns[@]}" > "$log" 2>&1 || status=$?
else
  echo "$files" | xargs -P "$jobs" -n 4 "$CLANG_TIDY" -p "$build" --quiet "$extra" > "$log" 2>&1 ||
    status=$?
fi
sed -i "s/\x1b\[[0-9;]*m//g" "$log"
warnings=$(grep -cE '(warning|error): .*\[[a-z]+-[a-zA-Z0-9.-]+(,[^]]*)?\]$' "$log" || true)
if [ "$status" -ne 0 ] || [ "$warnings" -gt 0 ]; then
  grep -E -A3 '(warning|error): ' "$log" >&2 || tail -n 40 "$log" >&2
  echo "check_tidy.sh: clang-tidy found $warnings problem(s) (exit $status)" >&2
  exit 1
fi
echo "check_tidy.sh: clang-tidy clean on the $(echo "$files" | wc -l) .cc files of lib/ and apps/"
