#!/usr/bin/env python3
"""Writes made-up results directories that scripts/plot.py has never seen:

    python3 tests/plots/fake_results.py OUTDIR

OUTDIR/generic        a plant named "stirred_tank_x" (unknown to plot.py) with 3 states
                      (c_a, level, v) and 2 controls (q_in, heat): trajectory.csv with
                      ref_<state>, ref_<control>, meas_<state> and est_<state> columns,
                      solves.csv (solve times over three decades, 3 failed), plans.csv,
                      summary.json (status degraded)
OUTDIR/generic_bare   the same trajectory.csv alone (no summary.json, no scenario):
                      states known only from the meas_/est_ columns
OUTDIR/generic_old    t, states, controls, ref_<state> only (the older format), no summary
OUTDIR/sweep_fake     sweep.csv over a numeric and a vector-valued key, with ok, degraded
                      and failed points (a failed point has no RMSE and no solve time)
OUTDIR/not_results    a directory with unrelated files

Standard library only; the values are smooth functions, nothing is simulated.
"""

import json
import math
import os
import sys

STATES = ["c_a", "level", "v"]
CONTROLS = ["q_in", "heat"]


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(x if isinstance(x, str) else repr(float(x)) for x in r) + "\n")


def state(t):
    return [math.exp(-t) * math.cos(3 * t), 1.0 - math.exp(-2 * t), 0.5 * math.sin(2 * t)]


def control(t):
    return [2.0 + math.sin(t), -1.0 + 0.5 * math.cos(2 * t)]


def ref(t):
    return [0.0, 1.0, 0.25 * math.sin(2 * t)], [2.0, -1.0]


def trajectory_rows(ts, extra=True):
    rows = []
    for k, t in enumerate(ts):
        x, u = state(t), control(t)
        rx, ru = ref(t)
        r = [t] + x + u + rx
        if extra:
            noise = [0.03 * math.sin(17 * k + i) for i in range(3)]
            r += ru + [a + n for a, n in zip(x, noise)] + [a + 0.3 * n for a, n in zip(x, noise)]
        rows.append(r)
    return rows


def main(out):
    dt = 0.1
    ts = [round(k * dt, 10) for k in range(41)]
    header = (["t"] + STATES + CONTROLS + ["ref_" + s for s in STATES] + ["ref_" + c for c in CONTROLS]
              + ["meas_" + s for s in STATES] + ["est_" + s for s in STATES])

    g = os.path.join(out, "generic")
    os.makedirs(g, exist_ok=True)
    write_csv(os.path.join(g, "trajectory.csv"), header, trajectory_rows(ts))
    failed = {5, 6, 30}
    solves = []
    for k, t in enumerate(ts[:-1]):
        wall = 2e-4 * 10 ** (3.0 * ((k * 7) % 11) / 10.0)  # 0.2 ms .. 0.2 s
        status = "Maximum_CpuTime_Exceeded" if k in failed else "Solve_Succeeded"
        solves.append([t, status, 0 if k == 6 else 3 + k % 4, 1.0 / (1 + k), 1e-9, wall, wall / 5])
    write_csv(os.path.join(g, "solves.csv"),
              ["t", "status", "iterations", "objective", "constraint_violation", "solve_wall_s",
               "eval_wall_s"], solves)
    plans = []
    N = 8
    for k, t0 in enumerate(ts[:-1:2]):
        for j in range(N + 1):
            t = t0 + j * dt
            x = [a * (1 - 0.04 * j) for a in state(t)]
            plans.append([t0, float(j), t] + x + control(t))
    write_csv(os.path.join(g, "plans.csv"), ["t_solve", "k", "t"] + STATES + CONTROLS, plans)
    x_end = state(ts[-1])
    summary = {
        "scenario": "stirred_tank_made_up", "plant": "stirred_tank_x",
        "controller": {"type": "nmpc", "method": "direct_transcription"},
        "status": "degraded", "t0": 0.0, "t_end": ts[-1], "samples": len(ts) - 1,
        "final_state": dict(zip(STATES, x_end)),
        "solves": {"count": len(solves), "failures": len(failed), "fallbacks": len(failed),
                   "iterations": {"mean": 4.0, "max": 6}},
        "tracking_rmse": {"c_a": 0.2, "level": 0.3, "v": 0.1},
    }
    with open(os.path.join(g, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)

    b = os.path.join(out, "generic_bare")
    os.makedirs(b, exist_ok=True)
    write_csv(os.path.join(b, "trajectory.csv"), header, trajectory_rows(ts))

    o = os.path.join(out, "generic_old")
    os.makedirs(o, exist_ok=True)
    write_csv(os.path.join(o, "trajectory.csv"),
              ["t"] + STATES + CONTROLS + ["ref_" + s for s in STATES], trajectory_rows(ts, False))

    s = os.path.join(out, "sweep_fake")
    os.makedirs(s, exist_ok=True)
    rows = []
    k = 0
    for x0 in ["[1,0]", "[0.5,0]", "[3.1,0]"]:
        for n in [5, 10, 20, 40]:
            status = "ok"
            if x0 == "[3.1,0]" and n == 5:
                status = "failed"
            elif x0 == "[3.1,0]" or n == 40:
                status = "degraded"
            fails = 0 if status == "ok" else (2 if status == "degraded" else 9)
            med = "" if status == "failed" else repr(1e-4 * n ** 1.6)
            rmse = "" if status == "failed" else repr(0.1 + 0.02 * n + (0.5 if x0 == "[3.1,0]" else 0))
            code = {"ok": "0", "degraded": "3", "failed": "1"}[status]
            rmse2 = "" if status == "failed" else repr(0.3 + 0.01 * n)
            rows.append(["p%03d" % k, str(n), '"%s"' % x0, status, code, "40", "40", str(fails), med,
                         med, "3.5", "", rmse, rmse2, rmse, "0.5"])
            k += 1
    write_csv(os.path.join(s, "sweep.csv"),
              ["point", "controller.N", "plant.x0", "status", "exit_code", "samples", "solves",
               "failures", "solve_median_s", "solve_p95_s", "iterations_mean", "position_rmse_m",
               "rmse_c_a", "rmse_level", "rmse_v", "wall_s"], rows)
    with open(os.path.join(s, "sweep.json"), "w") as f:
        json.dump({"grids": [{"path": "controller.N"}, {"path": "plant.x0"}],
                   "rmse_units": {"position_rmse_m": "m", "rmse_c_a": "mol/l",
                                  "rmse_level": "m^3", "rmse_v": "m/s"}}, f)

    n = os.path.join(out, "not_results")
    os.makedirs(n, exist_ok=True)
    with open(os.path.join(n, "notes.txt"), "w") as f:
        f.write("not results\n")
    with open(os.path.join(n, "data.csv"), "w") as f:
        f.write("a,b\n1,2\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        sys.exit(2)
    main(sys.argv[1])
