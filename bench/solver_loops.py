#!/usr/bin/env python3
"""Ipopt vs SQP vs RTI on one closed-loop scenario: whole-process runs of
nmpc-sim, the configurations interleaved (run i of every configuration
before run i + 1 of any), medians over the runs.

  python3 bench/solver_loops.py build/apps/nmpc-sim/nmpc-sim \\
          scenarios/quad_lemniscate_dt.yaml 21 [--set key=value ...]

Configurations (each with the scenario's own other keys, plus the extra
--set arguments):
  ipopt : controller.solver=ipopt
  sqp   : controller.solver=sqp (Gauss-Newton, converged to sqp.tol)
  sqp_exact : controller.solver=sqp, controller.sqp.hessian=exact
  rti   : controller.solver=sqp, controller.sqp.rti=true

Prints, per configuration, the medians of the process wall time, of the
run's total solve wall time (summary.json solves.solve_wall_s.total), of
the per-run median solve time, the mean SQP/Ipopt iterations per solve and
the position RMSE, and the ratios of the process and total solve times to
Ipopt's. A benchmark, not a test: the figures depend on the machine and its
load (the load average is printed before and after).
"""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

CONFIGS = [
    ("ipopt", ["controller.solver=ipopt"]),
    ("sqp", ["controller.solver=sqp"]),
    ("sqp_exact", ["controller.solver=sqp", "controller.sqp.hessian=exact"]),
    ("rti", ["controller.solver=sqp", "controller.sqp.rti=true"]),
]


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    binary, scenario, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
    extra = []
    args = sys.argv[4:]
    while args:
        if args[0] == "--set" and len(args) > 1:
            extra += ["--set", args[1]]
            args = args[2:]
        else:
            sys.exit("unexpected argument " + args[0])
    res = {name: {"wall": [], "solve": [], "median": [], "it": [], "rmse": []} for name, _ in CONFIGS}
    work = tempfile.mkdtemp(prefix="solver_loops_")
    print("load average before:", os.getloadavg())
    try:
        for i in range(reps):
            for name, sets in CONFIGS:
                out = os.path.join(work, f"{name}_{i}")
                cmd = [binary, "run", scenario, "-o", out] + extra
                for s in sets:
                    cmd += ["--set", s]
                t = time.perf_counter()
                p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                wall = time.perf_counter() - t
                if p.returncode != 0:
                    sys.exit(f"{name}: exit {p.returncode}: {p.stderr.decode()}")
                with open(os.path.join(out, "summary.json")) as f:
                    summary = json.load(f)
                r = res[name]
                r["wall"].append(wall)
                r["solve"].append(summary["solves"]["solve_wall_s"]["total"])
                r["median"].append(summary["solves"]["solve_wall_s"]["median"])
                r["it"].append(summary["solves"]["iterations"]["mean"])
                r["rmse"].append(summary["tracking_rmse"].get("position", float("nan")))
                shutil.rmtree(out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("load average after:", os.getloadavg())
    med = {n: {k: statistics.median(v) for k, v in r.items()} for n, r in res.items()}
    base = med["ipopt"]
    print(f"{reps} runs each of {scenario}")
    print("| solver | process wall | total solve time | median solve | iterations / solve | position RMSE | process / Ipopt's | solve time / Ipopt's |")
    print("|---|---|---|---|---|---|---|---|")
    for name, _ in CONFIGS:
        m = med[name]
        print(f"| {name} | {m['wall']:.3f} s | {1e3 * m['solve']:.2f} ms | {1e3 * m['median']:.3f} ms "
              f"| {m['it']:.2f} | {m['rmse']:.5g} m | {m['wall'] / base['wall']:.2f} "
              f"| {m['solve'] / base['solve']:.3f} |")


if __name__ == "__main__":
    main()
