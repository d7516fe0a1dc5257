#!/usr/bin/env bash
# A/B benchmark of controller.threads on the quadcopter DT and DS closed
# loops: RUNS rounds, each running every (method, threads) pair once, so the
# two settings see the same machine load (interleaved). Prints the medians of
# the whole process's wall time, the total solve time, the time in our
# derivative callbacks (eval_wall_s), Ipopt's own time (solve - callbacks)
# and the callback fraction. With -B BASELINE, every run is made with both
# binaries in turn (an interleaved A/B of two builds, e.g. the previous
# commit's), and the table has a row per binary. A benchmark, not a test.
#
#   scripts/bench_threads.sh [-r RUNS] [-b BINARY] [-B BASELINE] [-t "1 2"]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=9
bin="$root/build/apps/nmpc-sim/nmpc-sim"
threads="1 2"
baseline=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -r|--runs) runs="$2"; shift 2 ;;
    -b|--binary) bin="$2"; shift 2 ;;
    -B|--baseline) baseline="$2"; shift 2 ;;
    -t|--threads) threads="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "no nmpc-sim binary at $bin (build first, or pass -b)" >&2; exit 2; }
[[ -z "$baseline" || -x "$baseline" ]] || { echo "no baseline binary at $baseline" >&2; exit 2; }
command -v python3 >/dev/null || { echo "needs python3" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
binaries="current"
[[ -n "$baseline" ]] && binaries="baseline current"
for ((r = 0; r < runs; ++r)); do
  for m in dt ds; do
    for th in $threads; do
      for which in $binaries; do
        b="$bin"
        [[ "$which" == baseline ]] && b="$baseline"
        t0=$(date +%s.%N)
        "$b" run "$root/scenarios/quad_lemniscate_$m.yaml" -o "$tmp/out" --force -q \
          --set controller.threads="$th" >/dev/null
        t1=$(date +%s.%N)
        python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))["solves"]; print(sys.argv[2], sys.argv[3], sys.argv[6], float(sys.argv[5]) - float(sys.argv[4]), d["solve_wall_s"]["total"], d["eval_wall_s"]["total"], d["failures"])' \
          "$tmp/out/summary.json" "$m" "$th" "$t0" "$t1" "$which" >>"$tmp/rows"
      done
    done
  done
done
python3 - "$tmp/rows" "$runs" <<'PY'
import collections, statistics as st, sys
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    m, th, which, wall, solve, ev, fail = line.split()
    rows[(m, int(th), which)].append((float(wall), float(solve), float(ev), int(fail)))
both = len({k[2] for k in rows}) > 1
name = {"dt": "direct transcription", "ds": "direct shooting"}
print(f"| method | threads |{' binary |' if both else ''} runs | whole process | total solve | callbacks | Ipopt (solve - callbacks) | callbacks / solve | failed solves |")
print("|---|---|" + ("---|" if both else "") + "---|---|---|---|---|---|---|")
for (m, th, which), v in sorted(rows.items(), key=lambda kv: (kv[0][0] != "dt", kv[0][1], kv[0][2])):
    med = lambda i: st.median(x[i] for x in v)
    col = f" {which} |" if both else ""
    print(f"| {name[m]} | {th} |{col} {len(v)} | {1e3*med(0):.0f} ms | {1e3*med(1):.1f} ms | {1e3*med(2):.1f} ms | "
          f"{1e3*st.median(x[1]-x[2] for x in v):.1f} ms | {100*st.median(x[2]/x[1] for x in v):.0f} % | {max(x[3] for x in v)} |")
PY
