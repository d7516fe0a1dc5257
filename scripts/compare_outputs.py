#!/usr/bin/env python3
"""Compare the outputs of two nmpc-sim binaries on every shipped scenario.

    python3 scripts/compare_outputs.py BEFORE_BINARY AFTER_BINARY [SCENARIO ...]

For a restructuring that must change no result. Every scenario under
scenarios/ and scenarios/equations/ (or the ones named) is run with both
binaries: `nmpc-sim run` when it has a controller, `nmpc-sim trajopt` when it
has a trajopt section, and `nmpc-sim validate --dump` always. Compared:
- the exit codes and the resolved scenario (`validate --dump`), exactly;
- every output file byte for byte, except the measured times: in CSV files
  the columns whose name contains "wall", in JSON files the keys that hold a
  measured time (`*wall_s*`, `real_time_factor`, `timings`), which vary run to
  run; everything else in those files (statuses, counts, objectives, states,
  RMSEs) must be identical.
Prints one line per scenario and exits 1 if anything differs.
"""
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def is_time_key(key):
    return "wall" in key or key in ("real_time_factor", "timings", "eta_s")


def strip_times(value):
    if isinstance(value, dict):
        return {k: strip_times(v) for k, v in value.items() if not is_time_key(k)}
    if isinstance(value, list):
        return [strip_times(v) for v in value]
    return value


def csv_without_times(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    keep = [i for i, name in enumerate(rows[0]) if "wall" not in name]
    return [[r[i] if i < len(r) else None for i in keep] for r in rows]


def comparable(path):
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".json"):
        return json.dumps(strip_times(json.loads(data)), sort_keys=False)
    if path.endswith(".csv"):
        header = data.split(b"\n", 1)[0]
        if b"wall" in header:
            return csv_without_times(data.decode())
    return data


def files_under(directory):
    out = {}
    for base, _, names in os.walk(directory):
        for n in names:
            p = os.path.join(base, n)
            out[os.path.relpath(p, directory)] = p
    return out


def sections(scenario):
    """Which commands a scenario takes, from its resolved dump."""
    text = open(scenario).read()
    has = lambda key: any(line.startswith(key + ":") for line in text.splitlines())
    cmds = []
    if has("controller"):
        cmds.append("run")
    if has("trajopt"):
        cmds.append("trajopt")
    return cmds


def run(binary, args, cwd):
    p = subprocess.run([binary] + args, cwd=cwd, capture_output=True, timeout=600)
    return p.returncode, p.stdout


def compare_one(before, after, scenario, work):
    diffs = []
    scen = os.path.abspath(scenario)
    rc_a, dump_a = run(before, ["validate", scen, "--dump"], work)
    rc_b, dump_b = run(after, ["validate", scen, "--dump"], work)
    if rc_a != rc_b or dump_a != dump_b:
        diffs.append(f"validate --dump differs (exit {rc_a} vs {rc_b})")
    for cmd in sections(scenario):
        outs = []
        for tag, binary in (("before", before), ("after", after)):
            out = os.path.join(work, tag, os.path.basename(scenario) + "." + cmd)
            rc, _ = run(binary, [cmd, scen, "-o", out, "-q", "--allow-degraded"], work)
            outs.append((rc, out))
        (rc_a, out_a), (rc_b, out_b) = outs
        if rc_a != rc_b:
            diffs.append(f"{cmd}: exit {rc_a} vs {rc_b}")
        fa, fb = files_under(out_a), files_under(out_b)
        if sorted(fa) != sorted(fb):
            diffs.append(f"{cmd}: files {sorted(set(fa) ^ set(fb))} in one only")
        for rel in sorted(set(fa) & set(fb)):
            if comparable(fa[rel]) != comparable(fb[rel]):
                diffs.append(f"{cmd}: {rel} differs")
    return diffs


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    before, after = (os.path.abspath(b) for b in sys.argv[1:3])
    scenarios = sys.argv[3:] or sorted(
        os.path.join(d, f)
        for d in (os.path.join(ROOT, "scenarios"), os.path.join(ROOT, "scenarios", "equations"))
        for f in os.listdir(d) if f.endswith(".yaml"))
    failed = 0
    with tempfile.TemporaryDirectory(prefix="nmpc-compare-") as work:
        for s in scenarios:
            diffs = compare_one(before, after, s, work)
            name = os.path.relpath(s, ROOT)
            if diffs:
                failed += 1
                print(f"DIFFERS {name}: " + "; ".join(diffs))
            else:
                print(f"same    {name} ({', '.join(['validate'] + sections(s))})")
    print(f"{len(scenarios) - failed} of {len(scenarios)} scenarios identical")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
