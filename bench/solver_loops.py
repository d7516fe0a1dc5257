#!/usr/bin/env python3
"""Ipopt vs SQP vs RTI on closed-loop scenarios: whole-process runs of
nmpc-sim, everything interleaved (run i of every scenario, configuration and
binary before run i + 1 of any), medians over the runs.

  python3 bench/solver_loops.py build/apps/nmpc-sim/nmpc-sim \\
          scenarios/quad_lemniscate_dt.yaml[,scenarios/quad_lemniscate_hs.yaml] 21 \\
          [--base OTHER_NMPC_SIM] [--set key=value ...]

Configurations (each with the scenario's own other keys, plus the extra
--set arguments):
  ipopt : controller.solver=ipopt
  sqp   : controller.solver=sqp (Gauss-Newton, converged to sqp.tol)
  sqp_exact : controller.solver=sqp, controller.sqp.hessian=exact
  rti   : controller.solver=sqp, controller.sqp.rti=true
A configuration the binary refuses for a scenario (exit 2: e.g. solver sqp
with a method it does not support) is reported as such and skipped.

With --base, a second binary (e.g. an older build) runs the same commands,
interleaved with the first; its first run's trajectory.csv and solves.csv
(but the timing columns) are compared byte for byte with the first binary's.

Prints, per scenario, configuration and binary, the medians of the process
wall time and of its CPU time (user + system of the child, all threads,
start-up included: rusage), of the run's total solve wall time
(summary.json solves.solve_wall_s.total), of the per-run median solve time,
the mean SQP/Ipopt iterations per solve, the position RMSE, the ratios of
the process wall and CPU times and total solve times to Ipopt's (same
binary) and Ipopt's CPU time over the configuration's (the speed-up), and, when summary.json has them (runner/run_timings.h), the phase
medians: load, setup, simulate - solves, results, and the rest of the
process (its wall time minus load, setup, simulate and results: start-up
before main, writing summary.json and scenario.resolved.yaml, the commit,
the exit). Each round also runs `BINARY --version` once per binary (the
process start-up alone: exec, dynamic loading, static initialisers, exit)
and prints its medians. A benchmark, not a test: the figures depend on the
machine and its load (the load average is printed before and after).
"""
import json
import os
import shutil
import statistics
import sys
import tempfile
import time

CONFIGS = [
    ("ipopt", ["controller.solver=ipopt"]),
    ("sqp", ["controller.solver=sqp"]),
    ("sqp_exact", ["controller.solver=sqp", "controller.sqp.hessian=exact"]),
    ("rti", ["controller.solver=sqp", "controller.sqp.rti=true"]),
]
PHASES = ["load_s", "setup_s", "simulate_s", "solves_s", "results_s"]


def run(cmd):
    """(exit code, wall s, CPU s of the child, stderr text)."""
    err = tempfile.TemporaryFile()
    null = os.open(os.devnull, os.O_WRONLY)
    t = time.perf_counter()
    pid = os.posix_spawn(cmd[0], cmd, os.environ,
                         file_actions=[(os.POSIX_SPAWN_DUP2, null, 1),
                                       (os.POSIX_SPAWN_DUP2, err.fileno(), 2)])
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - t
    os.close(null)
    err.seek(0)
    return os.waitstatus_to_exitcode(status), wall, usage.ru_utime + usage.ru_stime, err.read().decode()


def strip_timing_columns(text, columns):
    """solves.csv without its wall-time columns."""
    lines = text.splitlines()
    if not lines:
        return text
    header = lines[0].split(",")
    drop = {i for i, name in enumerate(header) if name in columns}
    return "\n".join(",".join(c for i, c in enumerate(line.split(",")) if i not in drop) for line in lines)


def main():
    args = sys.argv[1:]
    positional, extra, base = [], [], None
    while args:
        if args[0] == "--set" and len(args) > 1:
            extra += ["--set", args[1]]
            args = args[2:]
        elif args[0] == "--base" and len(args) > 1:
            base = args[1]
            args = args[2:]
        elif args[0].startswith("--"):
            sys.exit("unexpected argument " + args[0])
        else:
            positional.append(args[0])
            args = args[1:]
    if len(positional) != 3:
        sys.exit(__doc__)
    binary, scenarios, reps = positional[0], positional[1].split(","), int(positional[2])
    binaries = [("this", os.path.abspath(binary))] + ([("base", os.path.abspath(base))] if base else [])
    keys = [(s, name, b) for s in scenarios for name, _ in CONFIGS for b, _ in binaries]
    res = {k: {"wall": [], "cpu": [], "solve": [], "median": [], "it": [], "rmse": [],
               **{p: [] for p in PHASES}, "rest": []} for k in keys}
    refused, identical = {}, {}
    startup = {b: {"wall": [], "cpu": []} for b, _ in binaries}
    work = tempfile.mkdtemp(prefix="solver_loops_")
    print("load average before:", os.getloadavg())
    try:
        for i in range(reps):
            for bname, bpath in binaries:
                code, wall, cpu, err = run([bpath, "--version"])
                if code != 0:
                    sys.exit(f"{bpath} --version: exit {code}: {err}")
                startup[bname]["wall"].append(wall)
                startup[bname]["cpu"].append(cpu)
            for scenario in scenarios:
                for name, sets in CONFIGS:
                    outs = {}
                    for bname, bpath in binaries:
                        key = (scenario, name, bname)
                        if key in refused:
                            continue
                        out = os.path.join(work, f"{bname}_{name}_{i}")
                        cmd = [bpath, "run", scenario, "-o", out] + extra
                        for s in sets:
                            cmd += ["--set", s]
                        code, wall, cpu, err = run(cmd)
                        if code == 2 and i == 0:
                            refused[key] = err.strip().splitlines()[0] if err.strip() else "exit 2"
                            continue
                        if code != 0:
                            sys.exit(f"{' '.join(cmd)}: exit {code}: {err}")
                        with open(os.path.join(out, "summary.json")) as f:
                            summary = json.load(f)
                        r = res[key]
                        r["wall"].append(wall)
                        r["cpu"].append(cpu)
                        r["solve"].append(summary["solves"]["solve_wall_s"]["total"])
                        r["median"].append(summary["solves"]["solve_wall_s"]["median"])
                        r["it"].append(summary["solves"]["iterations"]["mean"])
                        r["rmse"].append(summary["tracking_rmse"].get("position", float("nan")))
                        timings = summary.get("timings")
                        if timings and "load_s" in timings:
                            for p in PHASES:
                                r[p].append(timings[p])
                            r["rest"].append(wall - sum(timings[p] for p in PHASES if p != "solves_s"))
                        outs[bname] = out
                    if i == 0 and len(outs) == 2:
                        same = True
                        for f in ["trajectory.csv", "solves.csv"]:
                            a, b = (open(os.path.join(outs[x], f)).read() for x in ("this", "base"))
                            if f == "solves.csv":
                                cols = {"solve_wall_s", "eval_wall_s", "prepare_wall_s", "feedback_wall_s"}
                                a, b = strip_timing_columns(a, cols), strip_timing_columns(b, cols)
                            same = same and a == b
                        identical[(scenario, name)] = same
                    for out in outs.values():
                        shutil.rmtree(out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("load average after:", os.getloadavg())
    ms = lambda v: f"{1e3 * v:.1f}"
    for bname, bpath in binaries:
        print(f"{bname}: {bpath}; `--version` (start-up alone): median wall "
              f"{ms(statistics.median(startup[bname]['wall']))} ms, CPU "
              f"{ms(statistics.median(startup[bname]['cpu']))} ms")
    for scenario in scenarios:
        print(f"\n{reps} runs each of {scenario} {' '.join(extra)}")
        print("| solver | binary | process wall | process CPU | total solve time | median solve | "
              "iterations / solve | position RMSE | wall / Ipopt's | CPU / Ipopt's | Ipopt's CPU / CPU | "
              "solve / Ipopt's | load | setup | simulate − solves | results | rest of the process |")
        print("|" + "---|" * 18)
        for name, _ in CONFIGS:
            for bname, _ in binaries:
                key = (scenario, name, bname)
                if key in refused:
                    print(f"| {name} | {bname} | refused: {refused[key]} |" + " |" * 15)
                    continue
                m = {k: statistics.median(v) if v else float("nan") for k, v in res[key].items()}
                ref = res.get((scenario, "ipopt", bname))
                rm = {k: statistics.median(v) if v else float("nan") for k, v in ref.items()}
                phases = (f"{ms(m['load_s'])} ms | {ms(m['setup_s'])} ms | "
                          f"{ms(statistics.median([a - b for a, b in zip(res[key]['simulate_s'], res[key]['solves_s'])]))} ms | "
                          f"{ms(m['results_s'])} ms | {ms(m['rest'])} ms") if res[key]["load_s"] else "– | – | – | – | –"
                print(f"| {name} | {bname} | {ms(m['wall'])} ms | {ms(m['cpu'])} ms | {ms(m['solve'])} ms "
                      f"| {1e3 * m['median']:.3f} ms | {m['it']:.2f} | {m['rmse']:.5g} m "
                      f"| {m['wall'] / rm['wall']:.2f} | {m['cpu'] / rm['cpu']:.2f} | {rm['cpu'] / m['cpu']:.2f}× "
                      f"| {m['solve'] / rm['solve']:.3f} | {phases} |")
        if identical:
            for name, _ in CONFIGS:
                if (scenario, name) in identical:
                    print(f"  {name}: trajectory.csv and solves.csv (but timing columns) "
                          f"{'identical' if identical[(scenario, name)] else 'DIFFER'} between the binaries")


if __name__ == "__main__":
    main()
