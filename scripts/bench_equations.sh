#!/usr/bin/env bash
# Benchmark (not a test): the quadcopter NMPC closed loop with the built-in
# plant and with the same plant written as equations
# (scenarios/equations/quadcopter.yaml), for the three methods, interleaved
# in one series so that both see the same load.
#
#   bash scripts/bench_equations.sh [-r RUNS] [-b BINARY]
#
# Prints, per method, the medians over the runs of the whole-process wall time
# and of the total solve time (summary.json), and their ratios equations /
# built-in.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs=9
bin="$root/build/apps/nmpc-sim/nmpc-sim"
while getopts "r:b:" o; do
  case "$o" in r) runs="$OPTARG" ;; b) bin="$OPTARG" ;; *) exit 2 ;; esac
done
work="$(mktemp -d "${TMPDIR:-/tmp}/nmpc-bench-eq.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# The built-in twin: the same scenario with plant.type quadcopter and the
# same parameters.
python3 - "$root/scenarios/equations/quadcopter.yaml" "$work/builtin.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
lines, out, skip = text.split("\n"), [], False
for line in lines:
    if re.match(r"^  (states|controls|define|equations|units):", line):
        skip = True
        continue
    if skip and (line.startswith("    ") or line.startswith("          ")):
        continue
    skip = False
    out.append(line.replace("type: equations", "type: quadcopter"))
open(sys.argv[2], "w").write("\n".join(out))
PY
python3 - "$bin" "$root/scenarios/equations/quadcopter.yaml" "$work/builtin.yaml" "$runs" "$work" <<'PY'
import json, statistics, subprocess, sys, time
binary, eq, builtin, runs, work = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
methods = ["direct_transcription", "direct_shooting", "hermite_simpson"]
res = {(m, k): ([], []) for m in methods for k in ("builtin", "equations")}
for _ in range(runs):
    for m in methods:
        for k, path in (("builtin", builtin), ("equations", eq)):
            out = "%s/%s_%s" % (work, m, k)
            t = time.perf_counter()
            subprocess.run([binary, "run", path, "-o", out, "--force", "-q",
                            "--set", "controller.method=" + m], check=True, stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - t
            s = json.load(open(out + "/summary.json"))
            res[(m, k)][0].append(wall)
            res[(m, k)][1].append(s["solves"]["solve_wall_s"]["total"])
print("| method | built-in: process / solves | equations: process / solves | ratio process | ratio solves |")
print("|---|---|---|---|---|")
for m in methods:
    b = [statistics.median(v) for v in res[(m, "builtin")]]
    e = [statistics.median(v) for v in res[(m, "equations")]]
    print("| %s | %.3f s / %.3f s | %.3f s / %.3f s | %.2f | %.2f |"
          % (m, b[0], b[1], e[0], e[1], e[0] / b[0], e[1] / b[1]))
PY
