#!/usr/bin/env bash
# Hostile inputs, tried from the outside: every case runs nmpc-sim under a
# 2 GiB address-space limit (ulimit -v 2097152) and `timeout 20`, and must
#   - end by itself (no timeout: exit 124), never by a signal (abort 134,
#     segfault 139, ...), with the exit code the case names;
#   - print the message the case names (file:line:col or the argument);
#   - leave nothing behind when it is rejected (no results folder, no
#     .<name>.staging-<host>-<pid> folder);
#   - never exit 0 from a run whose summary.json counts a failed solve.
# The cases: every scenario of tests/data/bad (run: exit 2) and
# of tests/data/fuzz_regressions (exit 0 or 2), then command-line cases that
# need a FIFO, a device, a generated megabyte input, an override or a killed
# run. One line per case with its exit code; the script fails if any fails.
#
#   bash scripts/check_hostile_inputs.sh [NMPC_SIM_BINARY] [WORK_DIR]
#
# Run by ctest as cli.hostile_inputs (tests/CMakeLists.txt).
set -u
cd "$(dirname "$0")/.."
root=$(pwd)
bin=${1:-${NMPC_SIM:-build/apps/nmpc-sim/nmpc-sim}}
work=${2:-build/hostile_inputs}
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
failures=0
cases=0

# run_case NAME WANT_RC WANT_TEXT [OUTDIR] -- COMMAND...
#   WANT_RC: a number, or "0|2" for either. OUTDIR (or "-"): the -o target,
#   checked for debris when the command is rejected.
run_case() {
  local name=$1 want=$2 text=$3 outdir=$4
  shift 5
  local log="$work/logs/${name//[^A-Za-z0-9_.=-]/_}.log"
  mkdir -p "$work/logs"
  (
    cd "$work" || exit 99
    ulimit -v 2097152
    exec timeout 20 "$@"
  ) > "$log" 2>&1 < /dev/null
  local rc=$?
  local verdict=ok
  if [ "$rc" -eq 124 ]; then
    verdict="FAIL: still running after 20 s"
  elif [ "$rc" -ge 128 ]; then
    verdict="FAIL: killed by signal $((rc - 128))"
  elif ! [[ "|$want|" == *"|$rc|"* ]]; then
    verdict="FAIL: expected exit $want"
  elif [ -n "$text" ] && ! grep -qF -- "$text" "$log"; then
    verdict="FAIL: message lacks: $text"
  fi
  if [ "$verdict" = ok ] && [ "$outdir" != - ]; then
    local parent base
    parent=$(dirname "$outdir")
    base=$(basename "$outdir")
    if [ "$rc" -eq 2 ] && [ -e "$outdir" ]; then
      verdict="FAIL: a rejected command left $outdir"
    elif compgen -G "$parent/.$base.staging-*" > /dev/null; then
      verdict="FAIL: a staging folder was left in $parent"
    fi
    if [ "$rc" -eq 0 ] && [ -f "$outdir/summary.json" ] &&
       python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s.get("solves",{}).get("failures",0) else 1)' \
         "$outdir/summary.json" 2> /dev/null; then
      verdict="FAIL: exit 0 although summary.json counts failed solves"
    fi
  fi
  cases=$((cases + 1))
  if [ "$verdict" != ok ]; then
    failures=$((failures + 1))
    printf '%-58s exit %3d  %s\n' "$name" "$rc" "$verdict"
    sed -n '1,5p' "$log" | cut -c1-300 | sed 's/^/    | /'
  else
    printf '%-58s exit %3d  ok\n' "$name" "$rc"
  fi
}

# ---------------------------------------------------------------- corpus
for f in "$root"/tests/data/bad/*.yaml; do
  n=$(basename "$f" .yaml)
  expect=$(head -n 1 "$f" | sed -n 's/^# expect: //p')  # the first of its # expect: lines
  # `run` reads and checks the scenario as `validate` does, and must also
  # leave no results folder or staging folder behind.
  run_case "bad/$n run" 2 "$expect" "$work/out_$n" -- "$bin" run "$f" -q -o "$work/out_$n"
done
for f in "$root"/tests/data/fuzz_regressions/*; do
  [ "$(basename "$f")" = README.md ] && continue
  n=$(basename "$f")
  run_case "fuzz/$n validate" "0|2" "" - -- "$bin" validate "$f"
done

# ---------------------------------------------------------------- command line
good="$work/good.yaml"
cat > "$good" << 'EOF'
name: good
plant: {type: pendulum, x0: [1.0, 0.0]}
controller: {type: constant, u: 0}
simulation: {t_end: 0.1}
EOF

# Inputs that block or never end.
mkfifo "$work/fifo.yaml"
run_case "scenario is a FIFO" 2 "(file): expected a regular file (the scenario), found a FIFO" - -- \
  "$bin" validate "$work/fifo.yaml"
run_case "scenario is a directory" 2 "expected a regular file (the scenario), found a directory" - -- \
  "$bin" validate "$work"
run_case "scenario is /dev/zero" 2 "found a character device" - -- "$bin" validate /dev/zero
run_case "scenario is /dev/stdin" 2 "expected a regular file (the scenario)" - -- "$bin" validate /dev/stdin
mkfifo "$work/ref_fifo.csv"
cat > "$work/ref_fifo.yaml" << 'EOF'
name: ref_fifo
plant: {type: pendulum, x0: [1.0, 0.0]}
reference: {type: table, file: ref_fifo.csv}
controller: {type: constant, u: 0}
simulation: {t_end: 0.1}
EOF
run_case "reference table is a FIFO" 2 "ref_fifo.yaml:3:32: reference.file: $work/ref_fifo.csv: expected a regular file, found a FIFO" \
  "$work/out_ref_fifo" -- "$bin" run "$work/ref_fifo.yaml" -o "$work/out_ref_fifo"
run_case "reference table is /dev/zero (--set)" 2 "reference.file: /dev/zero: expected a regular file, found a character device" \
  "$work/out_ref_zero" -- "$bin" run "$work/ref_fifo.yaml" --set reference.file=/dev/zero -o "$work/out_ref_zero"
run_case "reference table is /dev/stdin (--set)" 2 "reference.file: /dev/stdin: expected a regular file" - -- \
  "$bin" validate "$work/ref_fifo.yaml" --set reference.file=/dev/stdin
cat > "$work/guess_fifo.yaml" << 'EOF'
name: guess_fifo
plant: {type: pendulum, x0: [0.0, 0.0]}
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 1
  state_guess: {type: table, file: ref_fifo.csv}
EOF
run_case "guess table is a FIFO (trajopt)" 2 "trajopt.state_guess.file: $work/ref_fifo.csv: expected a regular file, found a FIFO" \
  "$work/out_guess_fifo" -- "$bin" trajopt "$work/guess_fifo.yaml" -o "$work/out_guess_fifo"

# Resource exhaustion: generated inputs of a megabyte.
python3 - "$work" << 'EOF'
import sys
w = sys.argv[1]
head = "name: big\nplant: {type: pendulum, x0: [1.0, 0.0]}\n"
tail = "simulation: {t_end: 1.0}\n"
open(w + "/q_200000_rows.yaml", "w").write(
    head + "controller:\n  type: lqr\n  R: 1\n  Q: [" + ",".join(["[0]"] * 200000) + "]\n" + tail)
open(w + "/flow_list.yaml", "w").write(
    "name: big\nplant: {type: pendulum, x0: [" + ",".join(["0"] * 400000) + "]}\n"
    "controller: {type: constant, u: 0}\n" + tail)
open(w + "/megabyte_key.yaml", "w").write(
    head + "controller:\n  type: nmpc\n  method: direct_shooting\n  Q: 1\n  R: 1\n"
    "  ipopt:\n    options:\n      ? " + "k" * 1040000 + "\n      : 1\n" + tail)
open(w + "/megabyte_name.yaml", "w").write(
    "name: " + "n" * 1040000 + "\nplant: {type: pendulm, x0: [1.0, 0.0]}\n"
    "controller: {type: constant, u: 0}\n" + tail)
open(w + "/two_megabytes.yaml", "w").write(head + "# " + "x" * (2 << 20) + "\n" + tail)
open(w + "/many_errors.yaml", "w").write(
    head + "controller: {type: constant, u: 0}\n" + tail + "output:\n" +
    "".join("  k%d: 1\n" % i for i in range(20000)))
EOF
run_case "weight matrix of 200000 rows" 2 "q_200000_rows.yaml:6:6: controller.Q: expected a list of at most 1000 items, found 200000" \
  "$work/out_q" -- "$bin" run "$work/q_200000_rows.yaml" -o "$work/out_q"
run_case "flow list of 400000 numbers" 2 "plant.x0: expected a list of at most 100000 items, found 400000" - -- \
  "$bin" validate "$work/flow_list.yaml"
run_case "megabyte-long Ipopt option name" 2 "... (1040000 bytes)" - -- "$bin" validate "$work/megabyte_key.yaml"
run_case "megabyte-long name, misspelt plant" 2 "plant.type: expected one of quadcopter | acrobot | pendulum | planar_quadrotor | equations, found 'pendulm' (did you mean 'pendulum'?)" - -- \
  "$bin" validate "$work/megabyte_name.yaml"
run_case "scenario of 2 MiB" 2 "two_megabytes.yaml: (file): the scenario has 2097230 bytes, more than the limit of 1 MiB" - -- "$bin" validate "$work/two_megabytes.yaml"
run_case "20000 unknown keys: 100 listed" 2 "19900 more errors not shown" - -- "$bin" validate "$work/many_errors.yaml"
run_case "N = 1e9 by --set" 2 "controller.N: expected at most 10000, found 1000000000 (from --set controller.N=1000000000)" - -- \
  "$bin" validate "$root/scenarios/pendulum_nmpc_dt.yaml" --set controller.N=1000000000
run_case "t_end = 1e9 by --set" 2 "controller.dt: 1e+10 controller samples" - -- \
  "$bin" validate "$root/scenarios/pendulum_nmpc_dt.yaml" --set simulation.t_end=1e9
run_case "output.dt = 1e-9 by --set" 2 "output.dt: 2e+08 output rows" - -- \
  "$bin" validate "$root/scenarios/pendulum_nmpc_dt.yaml" --set output.dt=1e-9

# Non-finite numbers reaching the solver: a rod of 1e-300 m is in range but
# its dynamics overflow (g/L = Inf). Every solve fails and is recorded; the
# run ends by itself (exit 1: failed), never in the linear solver's loop.
run_case "pendulum L = 1e-300: non-finite dynamics" 1 "non-finite" "$work/out_tiny_L" -- \
  "$bin" run "$root/scenarios/pendulum_nmpc_dt.yaml" --set plant.params.L=1e-300 -o "$work/out_tiny_L"
run_case "pendulum m = 1e-300: every solve fails (degraded)" 3 "3 of 3 solves failed" "$work/out_tiny_m" -- \
  "$bin" run "$root/scenarios/pendulum_nmpc_dt.yaml" --set plant.params.m=1e-300 -o "$work/out_tiny_m"

# Silent acceptance and unlocated messages on the command line.
run_case "empty --set value" 2 "--set simulation.t_end=: empty value" - -- \
  "$bin" validate "$good" --set simulation.t_end=
run_case "--set value with a newline" 2 "name: expected printable text, found the control character \\x0a" - -- \
  "$bin" validate "$good" --set "name=a
b"
run_case "--set into a list" 2 "plant.x0.a: --set: 'x0' is not a map (line 2:29) (from --set plant.x0.a=1)" - -- "$bin" validate "$good" --set plant.x0.a=1
run_case "--set tolerance out of range" 2 "simulation.rtol: expected a tolerance in [1e-14, 1), found 1e-30 (from --set simulation.rtol=1e-30)" - -- \
  "$bin" validate "$good" --set simulation.rtol=1e-30
run_case "--set NaN" 2 "simulation.t_end: expected a finite number, found '.nan' (from --set simulation.t_end=.nan)" - -- \
  "$bin" validate "$good" --set simulation.t_end=.nan
run_case "sweep -j 0" 2 "-j 0: the number of points run at once must be 1 or more" "$work/sweep_j0" -- \
  "$bin" sweep "$good" --grid simulation.t_end=0.1,0.2 -j 0 -q -o "$work/sweep_j0"
run_case "sweep -j -1" 2 "-j -1: the number of points run at once must be 1 or more" "$work/sweep_jm1" -- \
  "$bin" sweep "$good" --grid simulation.t_end=0.1,0.2 -j -1 -q -o "$work/sweep_jm1"
run_case "output path with a newline" 2 "holds a control character" "$work/out
x" -- "$bin" run "$good" -o "$work/out
x"
run_case "output path with an escape sequence" 2 "holds a control character" "$work/out_esc" -- \
  "$bin" run "$good" -o "$work/out_esc$(printf '\033')[31m"
if compgen -G "$work/out_esc*" > /dev/null; then
  echo "output path with an escape sequence: FAIL: something was created"; failures=$((failures + 1))
fi

# Debris: staging folders of runs that were killed.
dead=$(sh -c 'echo $$')
mkdir -p "$work/.res.staging-$(uname -n)-$dead"
run_case "a dead run's staging folder is removed" 0 "" "$work/res" -- "$bin" run "$good" -q -o "$work/res"
cat > "$work/long.yaml" << 'EOF'
name: long
plant: {type: pendulum, x0: [1.0, 0.0]}
reference: {type: constant, state: 0, control: 0}
controller: {type: nmpc, method: direct_transcription, N: 40, dt: 0.01, Q: 1, R: 0.1}
simulation: {t_end: 600}
EOF
# --foreground: timeout kills only the run and reaps it (a zombie still counts as alive).
(cd "$work" && timeout --foreground -s KILL 1 "$bin" run long.yaml -q -o killed > /dev/null 2>&1)
compgen -G "$work/.killed.staging-*" > /dev/null ||
  { echo "SIGKILL case: FAIL: the killed run left no staging folder to clean"; failures=$((failures + 1)); }
run_case "after a run killed by SIGKILL, the next leaves no staging" 0 "" "$work/killed" -- \
  "$bin" run "$good" -q -o "$work/killed"

echo "check_hostile_inputs: $cases cases, $failures failed"
[ "$failures" -eq 0 ]
