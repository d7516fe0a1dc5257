#!/usr/bin/env bash
# Plots and animations for every shipped scenario by one command:
#
#   bash scripts/plot_all.sh OUTDIR
#
# Runs each scenarios/*.yaml into OUTDIR/<stem> (`nmpc-sim trajopt` when the
# file has a top-level `trajopt:` key, `nmpc-sim run` otherwise), then
# scripts/plot.py on every results directory (PNG figures + animation.html).
# The binary is ${NMPC_SIM:-build/apps/nmpc-sim/nmpc-sim} (relative to the
# repository root); the interpreter ${PYTHON:-python3}. Exit status: 0 when
# every scenario ran and plotted, 1 otherwise (the rest still run).
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"

if [ "$#" -ne 1 ] || [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  echo "usage: bash scripts/plot_all.sh OUTDIR" >&2
  exit 2
fi
outdir="$1"
bin="${NMPC_SIM:-build/apps/nmpc-sim/nmpc-sim}"
case "$bin" in /*) ;; *) [ -x "$bin" ] || bin="$root/$bin" ;; esac
if [ ! -x "$bin" ]; then
  echo "plot_all: no nmpc-sim binary at $bin (build it: bash scripts/setup.sh, or set NMPC_SIM)" >&2
  exit 2
fi
python="${PYTHON:-python3}"
mkdir -p "$outdir" || exit 2

failed=()
dirs=()
for yaml in "$root"/scenarios/*.yaml; do
  stem="$(basename "$yaml" .yaml)"
  if grep -q '^trajopt:' "$yaml"; then cmd=trajopt; else cmd=run; fi
  log="$outdir/$stem.log"
  start=$(date +%s.%N)
  "$bin" "$cmd" "$yaml" -o "$outdir/$stem" --force >"$log" 2>&1
  rc=$?
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  if [ "$rc" -ne 0 ] && [ ! -f "$outdir/$stem/summary.json" ]; then
    # exit 1 is a run that failed but wrote its results: still plotted.
    echo "plot_all: $stem: nmpc-sim $cmd failed (exit $rc), see $log" >&2
    failed+=("$stem")
    continue
  fi
  echo "plot_all: $stem: nmpc-sim $cmd -> $outdir/$stem (exit $rc, ${wall} s)"
  [ "$rc" -eq 0 ] || failed+=("$stem")
  dirs+=("$outdir/$stem")
done

if [ "${#dirs[@]}" -gt 0 ]; then
  "$python" "$root/scripts/plot.py" "${dirs[@]}" || failed+=("plot.py")
fi

if [ "${#failed[@]}" -gt 0 ]; then
  echo "plot_all: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "plot_all: ${#dirs[@]} scenarios run and plotted into $outdir"
