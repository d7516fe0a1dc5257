#!/usr/bin/env bash
# A short horizon sweep of the Hermite-Simpson quadcopter (N = 5, 10, 20, 40)
# on two cores, and a check of its table: one row per point, every run ok,
# no failed solve, 26 solves each. Usage: scripts/sweep_horizons.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${NMPC_SIM:-build/apps/nmpc-sim/nmpc-sim}
out=${1:-$(mktemp -d)/sweep}
"$bin" sweep scenarios/quad_lemniscate_hs.yaml --grid controller.N=5,10,20,40 -j 2 -o "$out" --force -q
csv="$out/sweep.csv"
python3 - "$csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["controller.N"] for r in rows] == ["5", "10", "20", "40"], rows
for r in rows:
    assert r["status"] == "ok" and r["exit_code"] == "0", r
    assert r["solves"] == "26" and r["failures"] == "0" and r["fallbacks"] == "0", r
    assert 0 < float(r["position_rmse_m"]) < 0.1, r
print("| N | position RMSE [m] | median solve [ms] | iterations |")
print("|---|---|---|---|")
for r in rows:
    print(f'| {r["controller.N"]} | {float(r["position_rmse_m"]):.4f} | {1e3*float(r["solve_median_s"]):.1f} | {float(r["iterations_mean"]):.1f} |')
print("sweep_horizons: 4 passed, 0 failed")
PY
