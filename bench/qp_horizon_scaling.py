#!/usr/bin/env python3
"""Time per stagewise-QP solve and per interior-point iteration against the
horizon N, from build/bench/bench_stagewise_qp (Google Benchmark):

  python3 bench/qp_horizon_scaling.py BENCH_BINARY [REPS] [--before OLD_BINARY]

Runs BENCH_BINARY with --benchmark_repetitions=REPS (default 5) and prints,
per benchmark (BM_QuadTrackingQp: the quadcopter NMPC's QP; BM_StagewiseQpSolve:
a random QP with many active bounds), the median CPU time per solve and per
IPM iteration for each N, the IPM iterations, and the exponent p of a
least-squares fit time ~ N^p (log-log) over all N. With --before, OLD_BINARY
(another build of the same benchmark) is run alternately with it, REPS times
each, and both are printed side by side for the benchmarks both have.
A benchmark, not a test: the figures depend on the machine and its load
(printed before and after).
"""
import json
import math
import os
import statistics
import subprocess
import sys


def fit_exponent(ns, ts):
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def run_once(binary):
    """One run of every benchmark: {(family, N): (cpu_us per solve, ipm iterations)}."""
    out = subprocess.run([binary, "--benchmark_format=json"], check=True,
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout
    rows = {}
    for b in json.loads(out)["benchmarks"]:
        family, n = b["name"].split("/")[:2]
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        rows[(family, int(n))] = (b["cpu_time"] * scale, b["ipm_iter"])
    return rows


def main():
    args = sys.argv[1:]
    before = None
    if "--before" in args:
        i = args.index("--before")
        before = args[i + 1]
        del args[i:i + 2]
    if not args:
        sys.exit(__doc__)
    binary = args[0]
    reps = int(args[1]) if len(args) > 1 else 5
    binaries = [("after", binary)] + ([("before", before)] if before else [])
    samples = {name: {} for name, _ in binaries}
    print("load average before:", os.getloadavg())
    for _ in range(reps):
        for name, path in binaries:
            for key, value in run_once(path).items():
                samples[name].setdefault(key, []).append(value)
    print("load average after:", os.getloadavg())
    families = sorted({f for f, _ in samples["after"]})
    for family in families:
        ns = sorted(n for f, n in samples["after"] if f == family)
        cols = [name for name, _ in binaries if (family, ns[0]) in samples[name]]
        print(f"\n{family}, {reps} runs, medians of CPU time")
        head = " | ".join(f"{c}: per solve | {c}: IPM iterations | {c}: per iteration" for c in cols)
        print(f"| N | {head} |")
        print("|---|" + "---|" * (3 * len(cols)))
        fits = {c: ([], []) for c in cols}
        for n in ns:
            cells = []
            for c in cols:
                runs = samples[c][(family, n)]
                solve = statistics.median(t for t, _ in runs)
                its = statistics.median(i for _, i in runs)
                per_it = statistics.median(t / i for t, i in runs)
                fits[c][0].append(solve)
                fits[c][1].append(per_it)
                cells.append(f"{solve:.1f} µs | {its:g} | {per_it:.2f} µs")
            print(f"| {n} | " + " | ".join(cells) + " |")
        for c in cols:
            print(f"{c}: per solve ~ N^{fit_exponent(ns, fits[c][0]):.3f}, "
                  f"per iteration ~ N^{fit_exponent(ns, fits[c][1]):.3f} (N = {ns[0]}..{ns[-1]})")


if __name__ == "__main__":
    main()
