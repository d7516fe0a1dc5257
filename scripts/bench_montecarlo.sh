#!/usr/bin/env bash
# Benchmark (not a test): the shipped 200-sample Monte Carlo study
# (scenarios/quad_montecarlo.yaml, README "Monte Carlo sweeps") with -j 2.
#
#   bash scripts/bench_montecarlo.sh [-r RUNS] [-j JOBS] [-b BINARY]
#
# Prints, per run, the sweep's wall time, the CPU time of the sweep and its
# points (user + system, from the shell's `times`), the load average before
# it, and the points' status; then the median wall time over the runs.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs=3
jobs=2
bin="$root/build/apps/nmpc-sim/nmpc-sim"
while getopts "r:j:b:" o; do
  case "$o" in r) runs="$OPTARG" ;; j) jobs="$OPTARG" ;; b) bin="$OPTARG" ;; *) exit 2 ;; esac
done
work="$(mktemp -d "${TMPDIR:-/tmp}/nmpc-bench-mc.XXXXXX")"
trap 'rm -rf "$work"' EXIT
walls=()
for r in $(seq 1 "$runs"); do
  load="$(cut -d' ' -f1 /proc/loadavg)"
  start=$(date +%s.%N)
  ( "$bin" sweep "$root/scenarios/quad_montecarlo.yaml" --samples 200 --seed 1 \
      --vary 'plant.params.m=normal(2,0.1)' --vary 'plant.x0[0]=uniform(1.5,2.5)' \
      -j "$jobs" -q -o "$work/run$r" && times ) > "$work/times$r" || true
  end=$(date +%s.%N)
  wall=$(python3 -c "print('%.1f' % ($end - $start))")
  walls+=("$wall")
  cpu=$(python3 - "$work/times$r" <<'PY'
import re, sys
# `times`: two lines "XmY.YYYs XmY.YYYs" (the shell, then its children)
total = 0.0
for m, s in re.findall(r"(\d+)m([\d.]+)s", open(sys.argv[1]).read()):
    total += int(m) * 60 + float(s)
print("%.1f" % total)
PY
)
  status=$(python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['counts']; print('%d points: %d ok, %d degraded, %d failed' % (c['points'], c['ok'], c['degraded'], c['failed']))" "$work/run$r/sweep.json")
  echo "run $r: wall ${wall} s, CPU ${cpu} s, load average before ${load}, ${status}"
done
python3 -c "import statistics,sys; print('median wall over %d runs: %.1f s (-j $jobs)' % (len(sys.argv)-1, statistics.median(map(float, sys.argv[1:]))))" "${walls[@]}"
