#!/usr/bin/env python3
"""Time per solver iteration against the horizon N, Ipopt vs SQP, on one
closed-loop scenario (direct transcription):

  python3 bench/solver_horizon_scaling.py build/apps/nmpc-sim/nmpc-sim \\
          scenarios/quad_lemniscate_dt.yaml 5 [N ...]

For each N (default 10 20 40 80 160 320) and solver (ipopt; sqp with the
Gauss-Newton Hessian), REPS runs of `nmpc-sim run SCENARIO --set
controller.N=N --set controller.threads=1 --set simulation.t_end=0.5`
(6 solves each), interleaved. Per run: the time per iteration = the sum of
solves.csv solve_wall_s over the sum of its iterations (Ipopt iterations,
SQP iterations = QP solves, each including the linearisation), and for SQP
the interior-point iterations per QP. Prints the medians over the runs and
the exponent p of a least-squares fit time ~ N^p (log-log). A benchmark,
not a test: the figures depend on the machine and its load.
"""
import csv
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile


def fit_exponent(ns, ts):
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    binary, scenario, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
    horizons = [int(a) for a in sys.argv[4:]] or [10, 20, 40, 80, 160, 320]
    solvers = ["ipopt", "sqp"]
    per_it = {(s, n): [] for s in solvers for n in horizons}
    qp_per = {n: [] for n in horizons}
    work = tempfile.mkdtemp(prefix="horizon_scaling_")
    print("load average before:", os.getloadavg())
    try:
        for i in range(reps):
            for n in horizons:
                for s in solvers:
                    out = os.path.join(work, f"{s}_{n}_{i}")
                    cmd = [binary, "run", scenario, "-o", out, "--set", f"controller.solver={s}",
                           "--set", f"controller.N={n}", "--set", "controller.threads=1",
                           "--set", "simulation.t_end=0.5"]
                    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                    if p.returncode != 0:
                        sys.exit(f"{s} N={n}: exit {p.returncode}: {p.stderr.decode()}")
                    with open(os.path.join(out, "solves.csv")) as f:
                        rows = list(csv.DictReader(f))
                    wall = sum(float(r["solve_wall_s"]) for r in rows)
                    its = sum(int(r["iterations"]) for r in rows)
                    per_it[(s, n)].append(wall / its)
                    if s == "sqp":
                        qp_per[n].append(sum(int(r["qp_iterations"]) for r in rows) / its)
                    shutil.rmtree(out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("load average after:", os.getloadavg())
    med = {k: statistics.median(v) for k, v in per_it.items()}
    print(f"{reps} runs each of {scenario} (t_end 0.5 s, 6 solves, threads 1)")
    print("| N | Ipopt, per iteration | SQP, per iteration (linearisation + QP) | IPM iterations per QP |")
    print("|---|---|---|---|")
    for n in horizons:
        print(f"| {n} | {1e3 * med[('ipopt', n)]:.3f} ms | {1e3 * med[('sqp', n)]:.3f} ms "
              f"| {statistics.median(qp_per[n]):.1f} |")
    for s in solvers:
        p = fit_exponent(horizons, [med[(s, n)] for n in horizons])
        print(f"{s}: time per iteration ~ N^{p:.2f} (N = {horizons[0]}..{horizons[-1]})")


if __name__ == "__main__":
    main()
