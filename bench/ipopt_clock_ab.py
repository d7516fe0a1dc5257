#!/usr/bin/env python3
"""A/B benchmark of Ipopt's clock in nmpc-sim: closed-loop runs of one
scenario with two nmpc-sim binaries, interleaved (A B, B A, ...), medians.

Build B without the executable's clock replacement:
  cmake -S . -B build-libclock -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DNMPC_SIM_APP_IPOPT_CLOCK=OFF \
        -DNMPC_SIM_BUILD_TESTS=OFF -DNMPC_SIM_BUILD_BENCHMARKS=OFF
  cmake --build build-libclock -j1 --target nmpc-sim
then
  python3 bench/ipopt_clock_ab.py build/apps/nmpc-sim/nmpc-sim \
          build-libclock/apps/nmpc-sim/nmpc-sim scenarios/quad_lemniscate_dt.yaml 31

Prints, per binary, the medians over the runs of the process wall time, of
its CPU time (user + system), of
the run's total solve wall time (summary.json solves.solve_wall_s.total) and
of the per-run median solve time. A benchmark, not a test: the figures depend
on the machine and its load (printed).
"""
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    a, b, scenario, reps = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    extra = sys.argv[5:]
    bins = [("A " + a, a), ("B " + b, b)]
    res = {name: {"wall": [], "cpu": [], "solve": [], "median": []} for name, _ in bins}
    work = tempfile.mkdtemp(prefix="ipopt_clock_ab_")
    print("load average before:", os.getloadavg())
    try:
        for r in range(reps):
            for name, binary in (bins if r % 2 == 0 else bins[::-1]):
                out = os.path.join(work, "run")
                shutil.rmtree(out, ignore_errors=True)
                c = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                subprocess.run([binary, "run", scenario, "-o", out, "--allow-degraded"] + extra,
                               check=True, capture_output=True)
                res[name]["wall"].append(time.perf_counter() - t)
                d = resource.getrusage(resource.RUSAGE_CHILDREN)
                res[name]["cpu"].append(d.ru_utime + d.ru_stime - c.ru_utime - c.ru_stime)
                with open(os.path.join(out, "summary.json")) as f:
                    s = json.load(f)["solves"]["solve_wall_s"]
                res[name]["solve"].append(s["total"])
                res[name]["median"].append(s["median"])
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("load average after:", os.getloadavg())
    for name, _ in bins:
        m = {k: statistics.median(v) for k, v in res[name].items()}
        print(f"{scenario} {name}: {reps} runs, medians: process wall {m['wall']:.4f} s, "
              f"process CPU (user + sys) {m['cpu']:.4f} s, solve total {m['solve']:.4f} s, median solve {1e3 * m['median']:.3f} ms")


if __name__ == "__main__":
    main()
