#!/usr/bin/env bash
# Closed-loop benchmark of the quadcopter NMPC scenarios (issue 3) and the
# acrobot swing-up solve (issue 4). A benchmark, not a test: it only prints.
#
#   scripts/bench_closed_loop.sh [-r RUNS] [-b BINARY] [-s "dt ds hs"] [--no-swingup]
#                                [--set KEY=VALUE]...
#
# For each scenarios/quad_lemniscate_<m>.yaml it runs the whole process
#   nmpc-sim run scenarios/quad_lemniscate_<m>.yaml -o DIR --force
# RUNS times (default 7) and prints a markdown table of medians over the runs:
# the process wall time (measured outside the process, start-up included),
# the run's median solve time, the total solve time, the fraction of the solve
# time spent in our derivative callbacks (eval_wall_s / solve_wall_s, both
# totals over the run), the mean Ipopt iterations per solve, failed solves and
# the position RMSE at the samples (all from summary.json). Then the same for
#   nmpc-sim trajopt scenarios/acrobot_swingup.yaml
# with the median solve_wall_s and iterations of the one Ipopt solve.
# --set overrides are passed to every quadcopter run (e.g. --set
# controller.threads=2).
# Needs jq (or python3) to read summary.json.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=7
bin="$root/build/apps/nmpc-sim/nmpc-sim"
methods="dt ds hs"
swingup=1
overrides=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -r|--runs) runs="$2"; shift 2 ;;
    -b|--binary) bin="$2"; shift 2 ;;
    -s|--scenarios) methods="$2"; shift 2 ;;
    --no-swingup) swingup=0; shift ;;
    --set) overrides+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "no nmpc-sim binary at $bin (build first, or pass -b)" >&2; exit 2; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# median of the numbers on stdin
median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) {print "nan"} else if (NR%2) {print a[(NR+1)/2]} else {print (a[NR/2]+a[NR/2+1])/2}}'; }
# json FILE EXPR: one value from summary.json
json() {
  if command -v jq >/dev/null 2>&1; then jq -r "$2" "$1"
  else python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$1" "$3"; fi
}
now() { date +%s.%N; }

declare -A name=([dt]="direct transcription" [ds]="direct shooting" [hs]="Hermite–Simpson")
if [[ ${#overrides[@]} -gt 0 ]]; then echo "overrides: ${overrides[*]}"; echo; fi
echo "| method | runs | whole process (median) | median solve | total solve | callbacks / solve | mean iterations | failed solves | position RMSE |"
echo "|---|---|---|---|---|---|---|---|---|"
for m in $methods; do
  scenario="$root/scenarios/quad_lemniscate_$m.yaml"
  : >"$tmp/wall" ; : >"$tmp/median" ; : >"$tmp/total" ; : >"$tmp/frac" ; : >"$tmp/iter"
  failed=0; rmse=nan
  for ((i = 0; i < runs; ++i)); do
    out="$tmp/run_$m"
    t0=$(now)
    "$bin" run "$scenario" -o "$out" --force "${overrides[@]}" >/dev/null
    t1=$(now)
    echo "$t1 - $t0" | bc -l >>"$tmp/wall"
    s="$out/summary.json"
    json "$s" '.solves.solve_wall_s.median' "d['solves']['solve_wall_s']['median']" >>"$tmp/median"
    json "$s" '.solves.solve_wall_s.total' "d['solves']['solve_wall_s']['total']" >>"$tmp/total"
    json "$s" '.solves.eval_wall_s.total / .solves.solve_wall_s.total' \
      "d['solves']['eval_wall_s']['total']/d['solves']['solve_wall_s']['total']" >>"$tmp/frac"
    json "$s" '.solves.iterations.mean' "d['solves']['iterations']['mean']" >>"$tmp/iter"
    f=$(json "$s" '.solves.failures' "d['solves']['failures']")
    failed=$((failed > f ? failed : f))
    rmse=$(json "$s" '.tracking_rmse.position' "d['tracking_rmse']['position']")
  done
  count=$(json "$out/summary.json" '.solves.count' "d['solves']['count']")
  printf "| %s | %d | %.3f s | %.2f ms | %.3f s | %.0f %% | %.2f | %d / %d | %.4f m |\n" \
    "${name[$m]}" "$runs" "$(median <"$tmp/wall")" "$(echo "1000 * $(median <"$tmp/median")" | bc -l)" \
    "$(median <"$tmp/total")" "$(echo "100 * $(median <"$tmp/frac")" | bc -l)" \
    "$(median <"$tmp/iter")" "$failed" "$count" "$rmse"
done

if [[ $swingup == 1 ]]; then
  : >"$tmp/solve" ; : >"$tmp/iter"; : >"$tmp/wall"
  for ((i = 0; i < runs; ++i)); do
    t0=$(now)
    "$bin" trajopt "$root/scenarios/acrobot_swingup.yaml" -o "$tmp/swingup" --force >/dev/null
    t1=$(now)
    echo "$t1 - $t0" | bc -l >>"$tmp/wall"
    s="$tmp/swingup/summary.json"
    json "$s" '.solve.solve_wall_s' "d['solve']['solve_wall_s']" >>"$tmp/solve"
    json "$s" '.solve.iterations' "d['solve']['iterations']" >>"$tmp/iter"
    status=$(json "$s" '.solve.status' "d['solve']['status']")
  done
  echo
  echo "| acrobot swing-up (trajopt) | runs | median solve | iterations | status | whole process (median) |"
  echo "|---|---|---|---|---|---|"
  printf "| Hermite–Simpson, N = 21 | %d | %.2f ms | %s | %s | %.3f s |\n" "$runs" \
    "$(echo "1000 * $(median <"$tmp/solve")" | bc -l)" "$(median <"$tmp/iter")" "$status" \
    "$(median <"$tmp/wall")"
fi
