#!/usr/bin/env python3
"""Plots and animations of nmpc-sim results directories.

    python3 scripts/plot.py DIR [DIR...]

DIR is a directory written by `nmpc-sim run` or `nmpc-sim trajopt`; its kind
is detected from the files present. Everything is written into DIR:

run (trajectory.csv)
  states.png           every state against its reference (quadcopter: the
                       reference's 6x2 grid, positions/angles left, rates right)
  controls.png         every control (zero-order hold steps for sampled
                       controllers) with controller.u_lower/u_upper
  path.png             x-y path against the reference (plants with x and y),
                       with the path constraints drawn (see below)
  solves.png           NLP solve wall time and Ipopt iterations per sample
                       (when solves.csv exists)
trajopt (plan.csv, open_loop.csv, stabilized.csv)
  trajopt_states.png   planned vs open-loop vs stabilized states
  trajopt_controls.png planned vs applied controls (the acrobot's torque)
  trajopt_path.png     x-y plan and replays (plants with x and y), with the
                       path constraints drawn
sweep (sweep.csv, from `nmpc-sim sweep`)
  sweep.png            the swept (and drawn) values against RMSE, solve time
                       and failed solves, points coloured by status
  montecarlo.png       with --samples: the envelope of the points'
                       trajectories over time (median, p5-p95 and min-max
                       bands; positions, else the first states) and
                       histograms of the position RMSE and the solve times
animation.html         quadcopter, acrobot, pendulum and planar quadrotor:
                       inline SVG + JavaScript, no external resources

Path constraints (controller.constraints / trajopt.constraints in
scenario.resolved.yaml) whose expression reads only the states x and y, pi and
numbers (e.g. "(x - 1)^2 + (y - 0.4)^2" >= 0.09, a disc) are drawn on the x-y
plots: the region where they are violated is shaded and its boundary outlined,
by evaluating the expression on a grid (^ as power; the plant-equation
functions). Any other constraint is not drawn.

Needs only Python 3 with Debian's python3-matplotlib and python3-numpy
(scripts/install-deps.sh installs them); the Agg backend, no display, no
network. Exit status: 0 when every DIR was plotted, 2 when a DIR is not a
results directory or cannot be read, 3 when matplotlib/numpy are missing.
"""

import csv
import html
import json
import math
import os
import re
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def _import_plotting():
    """Imports numpy and matplotlib (Agg); re-executes under Debian's python3
    when the interpreter on PATH (a virtualenv, pyenv) lacks them."""
    try:
        import numpy  # noqa: F401
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
        return
    except ImportError as e:
        error = e
    if (os.environ.get("NMPC_PLOT_REEXEC") != "1" and os.path.exists(SYSTEM_PYTHON)
            and os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)):
        os.environ["NMPC_PLOT_REEXEC"] = "1"
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
    sys.stderr.write(
        "plot.py: needs numpy and matplotlib (%s).\n"
        "  Debian: apt-get install python3-matplotlib python3-numpy "
        "(scripts/install-deps.sh installs them)\n" % error)
    sys.exit(3)


class ResultsError(Exception):
    """A directory that is not (or not a readable) results directory."""


# --------------------------------------------------------------------------
# A small YAML reader for scenario.resolved.yaml (block maps and sequences,
# flow [..] and {..}, plain and quoted scalars, comments). Debian's
# python3-yaml is not a dependency of the project, so this does not use it.

def _strip_comment(line):
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


_KEY_RE = re.compile(r"""^(?P<k>"[^"]*"|'[^']*'|[^\s:\[\]{}"'#][^:]*?)\s*:(?:\s+(?P<v>.*)|$)""")


def _split_key(s):
    m = _KEY_RE.match(s)
    if not m:
        return None
    k = m.group("k")
    if k[:1] in "\"'":
        k = k[1:-1]
    return k, (m.group("v") or "").strip()


def _scalar(tok):
    t = tok.strip()
    if t in ("", "~", "null", "Null", "NULL"):
        return None
    if t in ("true", "True", "TRUE"):
        return True
    if t in ("false", "False", "FALSE"):
        return False
    low = t.lower()
    if low in (".inf", "+.inf"):
        return math.inf
    if low == "-.inf":
        return -math.inf
    if low == ".nan":
        return math.nan
    if re.fullmatch(r"[-+]?\d+", t):
        return int(t)
    try:
        return float(t)
    except ValueError:
        return t


class _Flow:
    def __init__(self, s):
        self.s, self.i = s, 0

    def ws(self):
        while self.i < len(self.s) and self.s[self.i] in " \t":
            self.i += 1

    def peek(self):
        return self.s[self.i] if self.i < len(self.s) else ""

    def quoted(self):
        q = self.s[self.i]
        j = self.s.index(q, self.i + 1)
        while q == "'" and j + 1 < len(self.s) and self.s[j + 1] == "'":
            j = self.s.index(q, j + 2)
        text = self.s[self.i + 1:j]
        self.i = j + 1
        return text.replace("''", "'") if q == "'" else text

    def plain(self, stops):
        j = self.i
        while j < len(self.s) and self.s[j] not in stops:
            j += 1
        tok, self.i = self.s[self.i:j], j
        return _scalar(tok)

    def value(self, top=False):
        self.ws()
        c = self.peek()
        if c == "[":
            self.i += 1
            out = []
            self.ws()
            if self.peek() == "]":
                self.i += 1
                return out
            while True:
                out.append(self.value())
                self.ws()
                c = self.peek()
                self.i += 1
                if c == "]":
                    return out
                if c != ",":
                    raise ValueError("expected , or ] in %r" % self.s)
        if c == "{":
            self.i += 1
            out = {}
            self.ws()
            if self.peek() == "}":
                self.i += 1
                return out
            while True:
                self.ws()
                k = self.quoted() if self.peek() in "\"'" else self.plain(":,}")
                self.ws()
                if self.peek() != ":":
                    raise ValueError("expected : in %r" % self.s)
                self.i += 1
                out[str(k)] = self.value()
                self.ws()
                c = self.peek()
                self.i += 1
                if c == "}":
                    return out
                if c != ",":
                    raise ValueError("expected , or } in %r" % self.s)
        if c in "\"'":
            return self.quoted()
        if top:
            tok, self.i = self.s[self.i:], len(self.s)
            return _scalar(tok)
        return self.plain(",]}")


def _flow(s):
    p = _Flow(s)
    v = p.value(top=True)
    p.ws()
    if p.i != len(s):
        raise ValueError("trailing text in %r" % s)
    return v


def _is_item(s):
    return s == "-" or s.startswith("- ")


class _Yaml:
    def __init__(self, text):
        self.lines = []
        for raw in text.splitlines():
            line = _strip_comment(raw).rstrip()
            if not line.strip() or line.strip() in ("---", "..."):
                continue
            self.lines.append([len(line) - len(line.lstrip(" ")), line.strip()])
        self.i = 0

    def parse(self):
        return self.block(self.lines[0][0]) if self.lines else None

    def block(self, ind):
        return self.seq(ind) if _is_item(self.lines[self.i][1]) else self.map(ind)

    def seq(self, ind):
        out = []
        while self.i < len(self.lines):
            li, s = self.lines[self.i]
            if li != ind or not _is_item(s):
                break
            rest = s[1:].strip()
            if not rest:
                self.i += 1
                nested = self.i < len(self.lines) and self.lines[self.i][0] > ind
                out.append(self.block(self.lines[self.i][0]) if nested else None)
            elif rest[0] not in "[{\"'" and _split_key(rest) is not None:
                col = li + len(s) - len(s[1:].lstrip()) + 0
                self.lines[self.i] = [col, rest]
                out.append(self.map(col))
            else:
                self.i += 1
                out.append(_flow(rest))
        return out

    def map(self, ind):
        out = {}
        while self.i < len(self.lines):
            li, s = self.lines[self.i]
            if li < ind or (li == ind and _is_item(s)):
                break
            if li > ind:
                raise ValueError("unexpected indentation at %r" % s)
            kv = _split_key(s)
            if kv is None:
                raise ValueError("expected 'key: value', found %r" % s)
            k, v = kv
            self.i += 1
            nxt = self.lines[self.i] if self.i < len(self.lines) else None
            if v in ("|", "|-", "|+", ">", ">-", ">+"):
                parts = []
                while self.i < len(self.lines) and self.lines[self.i][0] > ind:
                    parts.append(self.lines[self.i][1])
                    self.i += 1
                out[k] = ("\n" if v[0] == "|" else " ").join(parts)
            elif v:
                out[k] = _flow(v)
            elif nxt and (nxt[0] > ind or (nxt[0] == ind and _is_item(nxt[1]))):
                out[k] = self.block(nxt[0])
            else:
                out[k] = None
        return out


def parse_yaml(text):
    return _Yaml(text).parse()


# --------------------------------------------------------------------------
# Names and labels. The results say which columns exist; states and controls
# are told apart from the files alone (see split_columns). The one table
# below only adds words and units for the plants this script knows; any other
# plant is labelled by its column names (and by summary.json "units" when the
# results carry such a map).

LABELS = {
    "quadcopter": {"x": ("position x", "m"), "y": ("position y", "m"), "z": ("altitude z", "m"),
                   "phi": ("roll", "rad"), "theta": ("pitch", "rad"), "psi": ("yaw", "rad"),
                   "u#": ("squared rotor speed", "rad$^2$/s$^2$")},
    "planar_quadrotor": {"x": ("horizontal position", "m"), "y": ("height", "m"),
                         "theta": ("attitude", "rad"), "u#": ("rotor thrust", "N")},
    "pendulum": {"theta": ("angle from hanging", "rad"), "omega": ("angular rate", "rad/s"),
                 "tau": ("torque at the pivot", "N m")},
    "acrobot": {"q1": ("shoulder angle (0 = hanging)", "rad"),
                "q2": ("elbow angle (relative)", "rad"), "tau": ("elbow torque", "N m")},
}

_GREEK = {"phi": r"\phi", "theta": r"\theta", "psi": r"\psi", "omega": r"\omega",
          "alpha": r"\alpha", "beta": r"\beta", "gamma": r"\gamma", "delta": r"\delta",
          "tau": r"\tau", "eta": r"\eta", "lambda": r"\lambda", "mu": r"\mu", "rho": r"\rho",
          "sigma": r"\sigma", "xi": r"\xi", "zeta": r"\zeta", "kappa": r"\kappa"}
_PREFIXES = ("ref_", "meas_", "est_", "dist_")


class Names:
    """Words, units and TeX labels of one results directory's columns."""

    def __init__(self, plant, states, units=None):
        self.table = LABELS.get(plant, {})
        self.states = list(states)
        self.units = units if isinstance(units, dict) else {}

    def _rate_of(self, name):
        """The state whose time derivative `name` is by its spelling (dx of x)."""
        if len(name) > 1 and name[0] == "d" and name[1:] in self.states:
            return name[1:]
        return None

    def _entry(self, name):
        if name in self.table:
            return self.table[name]
        if re.fullmatch(r"u\d+", name) and "u#" in self.table:
            return self.table["u#"]
        return None

    def unit(self, name):
        u = self.units.get(name)
        if isinstance(u, str):
            return u
        e = self._entry(name)
        if e:
            return e[1]
        base = self._rate_of(name)
        if base is not None:
            b = self.unit(base)
            return b + "/s" if b else ""
        return ""

    def words(self, name):
        e = self._entry(name)
        return e[0] if e else ""

    def tex(self, name):
        base = self._rate_of(name)
        if base is not None:
            return r"\dot{%s}" % _tex_base(base)
        return _tex_base(name)

    def label(self, name):
        unit = self.unit(name)
        return "$%s$" % self.tex(name) + (" [%s]" % unit if unit else "")


def _tex_base(name):
    if name in _GREEK:
        return _GREEK[name]
    m = re.fullmatch(r"([A-Za-z]+?)_?(\d+)", name)
    if m:
        return "%s_{%s}" % (_GREEK.get(m.group(1), m.group(1)), m.group(2))
    m = re.fullmatch(r"([A-Za-z]+)_([A-Za-z0-9]+)", name)
    if m:
        return r"%s_{\mathrm{%s}}" % (_GREEK.get(m.group(1), m.group(1)), m.group(2))
    return r"\mathrm{%s}" % name.replace("_", r"\_")


def split_columns(header, skip, summary, scenario):
    """(states, controls) of a trajectory-like CSV header: the columns are
    `skip` (t, or t_solve,k,t), the states, the controls, then prefixed
    columns (ref_<state>, ref_<control>, meas_<state>, est_<state>,
    dist_<state or control>: a disturbance, not plotted as a variable). The
    number of states comes, in this order, from summary.json's final_state
    (names), the meas_/est_ columns (states only), the ref_ columns when they
    cover only a leading part of the names, plant.x0 of the resolved
    scenario, and the length of a control bound; failing all of these every
    column is taken as a state (with a warning)."""
    names = [h for h in header if h not in skip and not h.startswith(_PREFIXES)]
    final = summary.get("final_state")
    if not isinstance(final, dict):
        final = None
        for r in (summary.get("replays") or {}).values():
            if isinstance(r, dict) and isinstance(r.get("final_state"), dict):
                final = r["final_state"]
                break
    if final:
        s = [n for n in final if n in names]
        if s:
            return s, [n for n in names if n not in s]
    present = set(header)
    nx = None
    for p in ("meas_", "est_"):
        idx = [i for i, n in enumerate(names) if p + n in present]
        if idx:
            nx = max(nx or 0, idx[-1] + 1)
    if nx is None:
        refd = [p + n in present for n in names for p in ("ref_",)]
        if any(refd) and not all(refd):
            k = refd.index(False)
            if not any(refd[k:]):
                nx = k
    plant = scenario.get("plant") if isinstance(scenario.get("plant"), dict) else {}
    if nx is None and isinstance(plant.get("x0"), list):
        nx = len(plant["x0"])
    if nx is None:
        for sec in ("controller", "trajopt"):
            c = scenario.get(sec)
            for key in ("u_lower", "u_upper"):
                v = c.get(key) if isinstance(c, dict) else None
                if isinstance(v, list) and 0 < len(v) < len(names):
                    nx = len(names) - len(v)
                    break
            if nx is not None:
                break
    if nx is None:
        sys.stderr.write("plot.py: warning: cannot tell states from controls in %s; "
                         "plotting every column as a state\n" % ",".join(header))
        nx = len(names)
    nx = max(0, min(nx, len(names)))
    return names[:nx], names[nx:]


class Table:
    """A CSV file: header names and float columns (strings kept for text)."""

    def __init__(self, path):
        import numpy as np
        self.path = path
        try:
            with open(path, newline="") as f:
                rows = [r for r in csv.reader(f) if r]
        except OSError as e:
            raise ResultsError("%s: cannot read: %s" % (path, e.strerror))
        except (csv.Error, UnicodeDecodeError) as e:
            raise ResultsError("%s: not a CSV file: %s" % (path, e))
        if not rows:
            raise ResultsError("%s: empty file (no header)" % path)
        self.header = [h.strip() for h in rows[0]]
        dup = sorted({h for h in self.header if self.header.count(h) > 1})
        if dup:
            raise ResultsError("%s: duplicated column %s" % (path, ", ".join(dup)))
        self.text = rows[1:]
        for k, r in enumerate(self.text):
            if len(r) != len(self.header):
                raise ResultsError("%s: row %d has %d fields, the header %d"
                                   % (path, k + 2, len(r), len(self.header)))
        values = [[_to_float(x) for x in r] for r in self.text]
        self.data = np.array(values, dtype=float).reshape(len(values), len(self.header))
        self.index = {h: i for i, h in enumerate(self.header)}

    def __len__(self):
        return self.data.shape[0]

    def has(self, name):
        return name in self.index

    def col(self, name):
        return self.data[:, self.index[name]]

    def strings(self, name):
        i = self.index[name]
        return [r[i].strip() for r in self.text]


def _to_float(x):
    try:
        return float(x)
    except ValueError:
        return math.nan


def _read_json(path):
    if not os.path.exists(path):
        return {}
    try:
        with open(path) as f:
            doc = json.load(f)
        return doc if isinstance(doc, dict) else {}
    except (OSError, ValueError) as e:
        sys.stderr.write("plot.py: warning: %s: %s (ignored)\n" % (path, e))
        return {}


def _read_scenario(path):
    if not os.path.exists(path):
        return {}
    try:
        with open(path) as f:
            doc = parse_yaml(f.read())
        return doc if isinstance(doc, dict) else {}
    except (OSError, ValueError) as e:
        sys.stderr.write("plot.py: warning: %s: %s (ignored)\n" % (path, e))
        return {}


class Results:
    def __init__(self, d):
        if not os.path.isdir(d):
            raise ResultsError("%s: no such directory" % d)
        self.dir = d
        has = lambda f: os.path.isfile(os.path.join(d, f))
        self.kinds = []
        if has("trajectory.csv"):
            self.kinds.append("run")
        if has("plan.csv") or has("open_loop.csv") or has("stabilized.csv"):
            self.kinds.append("trajopt")
        if has("sweep.csv"):
            self.kinds.append("sweep")
        if not self.kinds:
            present = sorted(os.listdir(d))
            raise ResultsError(
                "%s: not an nmpc-sim results directory: no trajectory.csv (written by "
                "`nmpc-sim run`), no plan.csv/open_loop.csv/stabilized.csv (written by "
                "`nmpc-sim trajopt`) and no sweep.csv (written by `nmpc-sim sweep`); found %s"
                % (d, ", ".join(present[:8]) or "nothing"))
        self.summary = _read_json(os.path.join(d, "summary.json"))
        self.scenario = _read_scenario(os.path.join(d, "scenario.resolved.yaml"))
        plant = self.scenario.get("plant") if isinstance(self.scenario.get("plant"), dict) else {}
        self.plant = str(self.summary.get("plant") or plant.get("type") or "")
        self.params = plant.get("params") if isinstance(plant.get("params"), dict) else {}
        if not self.params and isinstance(self.summary.get("params"), dict):
            self.params = self.summary["params"]
        self.name = str(self.summary.get("scenario") or self.scenario.get("name")
                        or os.path.basename(os.path.normpath(d)))
        self.tables = {}
        for f in ("trajectory", "solves", "plans", "plan", "open_loop", "stabilized", "sweep"):
            if has(f + ".csv"):
                self.tables[f] = Table(os.path.join(d, f + ".csv"))
        for k in ("trajectory", "plan", "sweep"):
            if k in self.tables and len(self.tables[k]) == 0:
                raise ResultsError("%s: %s.csv has no rows" % (d, k))
        self.states, self.controls = [], []
        first = next((self.tables[k] for k in ("trajectory", "plan", "stabilized", "open_loop")
                      if k in self.tables), None)
        if first is not None:
            if not first.has("t"):
                raise ResultsError("%s: no column t" % first.path)
            self.states, self.controls = split_columns(first.header, ("t",), self.summary,
                                                       self.scenario)
            if not self.states:
                raise ResultsError("%s: no state columns besides t" % first.path)
        self.names = Names(self.plant, self.states, self.summary.get("units"))

    def section(self, key):
        v = self.scenario.get(key)
        return v if isinstance(v, dict) else {}

    def title(self):
        parts = [self.plant or "plant ?"]
        if "run" in self.kinds:
            c = self.section("controller") or self.summary.get("controller") or {}
            desc = str(c.get("type", "?"))
            extra = c.get("method") or c.get("mode")
            if extra:
                desc += " (%s)" % extra
            parts.append(desc)
        else:
            parts.append("trajopt (%s)" % (self.section("trajopt").get("method")
                                           or self.summary.get("method") or "?"))
        if self.summary.get("status"):
            parts.append("status %s" % self.summary["status"])
        return "%s  \u2014  %s" % (self.name, ", ".join(parts))


def _bounds(section, key, n):
    """Scalar or vector bound from the resolved scenario, broadcast to n; None
    entries where absent or infinite."""
    v = section.get(key)
    if v is None:
        return [None] * n
    if not isinstance(v, list):
        v = [v] * n
    out = []
    for k in range(n):
        x = v[k] if k < len(v) else None
        out.append(float(x) if isinstance(x, (int, float)) and math.isfinite(x) else None)
    return out


# --------------------------------------------------------------------------
# Figures. Legends sit outside the axes (right of them, or below the figure),
# so they never cover data.

def _save(fig, path):
    import matplotlib.pyplot as plt
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
    return path


def _grid(names):
    """(nrows, ncols, position of panel k). Two columns, values left and their
    rates right, when the second half of the names are the first half's rates
    by spelling (x ... dx ...); two columns filled down when there are more
    than five panels; one column otherwise."""
    n = len(names)
    half = n // 2
    if n >= 4 and n % 2 == 0 and all(names[half + k] == "d" + names[k] for k in range(half)):
        return half, 2, lambda k: (k % half, k // half)
    if n > 5:
        rows = (n + 1) // 2
        return rows, 2, lambda k: (k % rows, k // rows)
    return n, 1, lambda k: (k, 0)


def _axes_grid(names, width=6.0, height=1.9, legend_room=2.2):
    import matplotlib.pyplot as plt
    rows, cols, where = _grid(names)
    fig, axs = plt.subplots(rows, cols, sharex=True, squeeze=False, layout="constrained",
                            figsize=(max(width * cols + 1.0 + legend_room, 8.0),
                                     max(height * rows + 1.3, 4.2)))
    used = {where(k) for k in range(len(names))}
    for r in range(rows):
        for c in range(cols):
            if (r, c) not in used:
                axs[r, c].set_visible(False)
    return fig, [axs[where(k)] for k in range(len(names))], axs, where


def _bottom_axes(axs, where, n):
    """The lowest used axes of every column (they carry the x label)."""
    low = {}
    for k in range(n):
        r, c = where(k)
        low[c] = max(low.get(c, -1), r)
    return [axs[r, c] for c, r in low.items()]


def _legend_right(ax, handles=None, labels=None, fontsize=8):
    """A legend outside ax, right of it (constrained layout makes room)."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    return ax.legend(handles, labels, fontsize=fontsize, loc="upper left",
                     bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, framealpha=0.9)


def _collect_legend(axes):
    """Unique (handle, label) pairs over several axes, in order of appearance."""
    seen, hs, ls = set(), [], []
    for ax in axes:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in seen and not l.startswith("_"):
                seen.add(l)
                hs.append(h)
                ls.append(l)
    return hs, ls


def _top_right(axes, where):
    """The axes in the top row of the rightmost column."""
    best = None
    for k, ax in enumerate(axes):
        r, c = where(k)
        if best is None or (c, -r) > (best[0], -best[1]):
            best = (c, r, ax)
    return best[2]


def _marker(n):
    return "o" if n <= 60 else None


def _sampled(res):
    c = res.section("controller")
    t = c.get("type")
    return t in ("nmpc", "constant") or (t == "lqr" and c.get("mode") == "discrete")


def plot_run_states(res):
    tr = res.tables["trajectory"]
    t = tr.col("t")
    n = len(res.states)
    fig, axes, grid, where = _axes_grid(res.states, height=1.75 if n >= 12 else 2.1)
    lo = _bounds(res.section("controller"), "x_lower", n)
    hi = _bounds(res.section("controller"), "x_upper", n)
    rmse = res.summary.get("tracking_rmse") or {}
    m = _marker(len(t))
    for k, (name, ax) in enumerate(zip(res.states, axes)):
        ax.plot(t, tr.col(name), color="tab:blue", lw=1.6, marker=m, ms=3, label="simulated")
        if tr.has("ref_" + name):
            ax.plot(t, tr.col("ref_" + name), color="tab:orange", lw=1.4, ls="--", label="reference")
        if tr.has("meas_" + name):
            ax.plot(t, tr.col("meas_" + name), ls="none", marker=".", ms=4, color="0.45",
                    alpha=0.8, label="measured")
        if tr.has("est_" + name):
            ax.plot(t, tr.col("est_" + name), color="tab:purple", lw=1.2, label="estimated")
        for b, lab in ((lo[k], "state bound"), (hi[k], "state bound")):
            if b is not None:
                ax.axhline(b, color="0.35", ls=":", lw=1.2, label=lab)
        ax.set_ylabel(res.names.label(name))
        words = res.names.words(name)
        if words:
            ax.set_title(words, fontsize=9, loc="left", color="0.3")
        if isinstance(rmse.get(name), (int, float)):
            unit = res.names.unit(name)
            ax.set_title("tracking RMSE %.2g %s" % (rmse[name], unit), fontsize=8, loc="right",
                         color="0.3")
        ax.grid(True, alpha=0.3)
    for ax in _bottom_axes(grid, where, n):
        ax.set_xlabel("t [s]")
    _legend_right(_top_right(axes, where), *_collect_legend(axes))
    fig.suptitle("%s\nstates against the reference" % res.title(), fontsize=11)
    return _save(fig, os.path.join(res.dir, "states.png"))


def plot_run_controls(res):
    import matplotlib.pyplot as plt
    tr = res.tables["trajectory"]
    t = tr.col("t")
    n = len(res.controls)
    if n == 0:
        return None
    rows, cols = (2, 2) if n == 4 else (n, 1)
    fig, axs = plt.subplots(rows, cols, figsize=(13 if cols == 2 else 11, max(2.4 * rows + 1.2, 4.0)),
                            sharex=True, squeeze=False, layout="constrained")
    axes = [axs[k // cols, k % cols] for k in range(n)]
    c = res.section("controller")
    lo, hi = _bounds(c, "u_lower", n), _bounds(c, "u_upper", n)
    step = "steps-post" if _sampled(res) else "default"
    for k, (name, ax) in enumerate(zip(res.controls, axes)):
        ax.plot(t, tr.col(name), color="tab:red", alpha=0.75, lw=1.8, drawstyle=step,
                label="applied" + (" (zero-order hold)" if step != "default" else ""))
        if tr.has("ref_" + name):
            ax.plot(t, tr.col("ref_" + name), color="k", lw=1.2, ls="--", drawstyle=step,
                    label="reference (feed-forward)")
        if lo[k] is not None:
            ax.axhline(lo[k], color="0.3", ls=":", lw=1.1, label="lower bound %g" % lo[k])
        if hi[k] is not None:
            ax.axhline(hi[k], color="0.3", ls="-.", lw=1.1, label="upper bound %g" % hi[k])
        ax.set_ylabel(res.names.label(name))
        words = res.names.words(name)
        if words:
            ax.set_title("%s %s" % (words, name) if n > 1 else words, fontsize=9, loc="left",
                         color="0.3")
        ax.grid(True, alpha=0.3)
        if cols == 1 or k % cols == cols - 1:
            # the right column (or the only one) carries the legends of its row
            row = [axes[j] for j in range(n) if j // cols == k // cols]
            _legend_right(ax, *_collect_legend(row))
    for ax in axs[-1, :]:
        ax.set_xlabel("t [s]")
    fig.suptitle("%s\ncontrols" % res.title(), fontsize=11)
    return _save(fig, os.path.join(res.dir, "controls.png"))


_CONSTRAINT_FUNCTIONS = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh",
                         "tanh", "exp", "log", "sqrt", "abs", "min", "max", "pow", "hypot")


def _xy_constraints(res):
    """(expression text, lower, upper) of the path constraints over x and y
    alone (see the module doc)."""
    section = res.section("controller") if "run" in res.kinds else res.section("trajopt")
    out = []
    for c in section.get("constraints") or []:
        if not isinstance(c, dict) or not isinstance(c.get("expr"), str):
            continue
        text = c["expr"]
        names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", text))
        if not names & {"x", "y"} or names - {"x", "y", "pi"} - set(_CONSTRAINT_FUNCTIONS):
            continue
        if re.search(r"[<>=!&|]", text):
            continue
        lo, hi = c.get("lower"), c.get("upper")
        lo = float(lo) if isinstance(lo, (int, float)) and math.isfinite(lo) else None
        hi = float(hi) if isinstance(hi, (int, float)) and math.isfinite(hi) else None
        if lo is not None or hi is not None:
            out.append((text, lo, hi))
    return out


def _draw_xy_constraints(ax, res):
    """Shades where each x-y path constraint is violated over the axes'
    current limits and outlines its boundary; returns how many were drawn."""
    import numpy as np
    cons = _xy_constraints(res)
    if not cons:
        return 0
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    X, Y = np.meshgrid(np.linspace(x0, x1, 400), np.linspace(y0, y1, 400))
    env = {"x": X, "y": Y, "pi": math.pi, "sin": np.sin, "cos": np.cos, "tan": np.tan,
           "asin": np.arcsin, "acos": np.arccos, "atan": np.arctan, "atan2": np.arctan2,
           "sinh": np.sinh, "cosh": np.cosh, "tanh": np.tanh, "exp": np.exp, "log": np.log,
           "sqrt": np.sqrt, "abs": np.abs, "min": np.minimum, "max": np.maximum,
           "pow": np.power, "hypot": np.hypot}
    drawn = 0
    for text, lo, hi in cons:
        try:
            with np.errstate(all="ignore"):
                G = eval(text.replace("^", "**"), {"__builtins__": {}}, env) + 0 * X
        except Exception:
            continue
        bad = np.zeros_like(X, dtype=bool)
        for level, below in ((lo, True), (hi, False)):
            if level is None:
                continue
            bad |= (G < level) if below else (G > level)
            ax.contour(X, Y, G, levels=[level], colors="0.25", linewidths=1.2, zorder=2)
        ax.contourf(X, Y, bad.astype(float), levels=[0.5, 1.5], colors=["0.6"], alpha=0.45,
                    zorder=1)
        drawn += 1
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    if drawn:
        import matplotlib.patches as mpatches
        ax.add_artist(ax.legend(handles=[mpatches.Patch(color="0.6", alpha=0.45,
                                                        label="path constraint violated")],
                                loc="lower right", fontsize=8))
    return drawn


def plot_trajopt_path(res):
    import matplotlib.pyplot as plt
    plan = res.tables.get("plan")
    if plan is None or not (plan.has("x") and plan.has("y")) or res.plant == "quadcopter":
        return None
    fig = plt.figure(figsize=(10, 6.5), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    for key, color, label in (("open_loop", "tab:orange", "open-loop replay"),
                              ("stabilized", "tab:blue", "stabilized replay")):
        t = res.tables.get(key)
        if t is not None and t.has("x") and t.has("y"):
            ax.plot(t.col("x"), t.col("y"), color=color, lw=1.6, label=label)
    x, y = plan.col("x"), plan.col("y")
    ax.plot(x, y, "o", color="k", ms=4, mfc="white", label="plan knots")
    ax.plot(x[:1], y[:1], "o", color="tab:green", ms=8, label="start")
    ax.plot(x[-1:], y[-1:], "s", color="tab:red", ms=8, label="end of plan")
    ax.set_xlabel(res.names.label("x"))
    ax.set_ylabel(res.names.label("y") if res.plant != "planar_quadrotor" else "y (height) [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    fig.canvas.draw()  # fixes the limits the constraints are drawn over
    _draw_xy_constraints(ax, res)
    _legend_right(ax, fontsize=9)
    fig.suptitle("%s\npath" % res.title(), fontsize=11)
    return _save(fig, os.path.join(res.dir, "trajopt_path.png"))


def plot_run_path(res):
    import matplotlib.pyplot as plt
    tr = res.tables["trajectory"]
    if not (tr.has("x") and tr.has("y") and "x" in res.states and "y" in res.states):
        return None
    three_d = "z" in res.states and res.plant == "quadcopter"
    fig = plt.figure(figsize=(14 if three_d else 10, 6.5), layout="constrained")
    ax = fig.add_subplot(1, 2 if three_d else 1, 1)
    x, y = tr.col("x"), tr.col("y")
    ref = tr.has("ref_x") and tr.has("ref_y")
    if ref:
        rx, ry = tr.col("ref_x"), tr.col("ref_y")
        if len(rx) > 1 and max(abs(rx[-1] - rx[0]), abs(ry[-1] - ry[0]), rx.ptp(), ry.ptp()) > 0:
            ax.plot(rx, ry, color="tab:orange", ls="--", lw=1.4, label="reference", zorder=3)
        else:
            ax.plot(rx[:1], ry[:1], color="tab:orange", marker="*", ms=14, ls="none",
                    label="reference (%g, %g)" % (rx[0], ry[0]))
    ax.plot(x, y, color="tab:blue", lw=1.8, marker=_marker(len(x)), ms=3, label="simulated")
    if tr.has("est_x") and tr.has("est_y"):
        ax.plot(tr.col("est_x"), tr.col("est_y"), color="tab:purple", lw=1.1, label="estimated")
    ax.plot(x[:1], y[:1], "o", color="tab:green", ms=8, label="start t = %g s" % tr.col("t")[0])
    ax.plot(x[-1:], y[-1:], "s", color="tab:red", ms=8, label="end t = %g s" % tr.col("t")[-1])
    ax.set_xlabel(res.names.label("x"))
    ax.set_ylabel(res.names.label("y") if res.plant != "planar_quadrotor" else "y (height) [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_title("top view" if three_d else "", fontsize=9, loc="left", color="0.3")
    fig.canvas.draw()  # fixes the limits the constraints are drawn over
    _draw_xy_constraints(ax, res)
    if three_d:
        a3 = fig.add_subplot(1, 2, 2, projection="3d")
        z = tr.col("z")
        if ref and tr.has("ref_z"):
            a3.plot(tr.col("ref_x"), tr.col("ref_y"), tr.col("ref_z"), color="tab:orange", ls="--",
                    lw=1.4, zorder=3)
        a3.plot(x, y, z, color="tab:blue", lw=1.8)
        a3.plot(x[:1], y[:1], z[:1], "o", color="tab:green", ms=7)
        a3.plot(x[-1:], y[-1:], z[-1:], "s", color="tab:red", ms=7)
        a3.set_xlabel("x [m]")
        a3.set_ylabel("y [m]")
        a3.set_zlabel("z [m]")
        a3.set_title("3-D path", fontsize=9, loc="left", color="0.3")
        zs = [z] + ([tr.col("ref_z")] if tr.has("ref_z") else [])
        import numpy as np
        zz = np.concatenate(zs)
        zz = zz[np.isfinite(zz)]
        if zz.size and zz.ptp() < 0.5:  # a flat path: show z to +-0.5 m, not to noise
            mid = 0.5 * (zz.min() + zz.max())
            a3.set_zlim(mid - 0.5, mid + 0.5)
    _legend_right(ax, fontsize=9)
    pos = (res.summary.get("tracking_rmse") or {}).get("position")
    sub = "path" + ("; position RMSE %.3g m" % pos if isinstance(pos, (int, float)) else "")
    fig.suptitle("%s\n%s" % (res.title(), sub), fontsize=11)
    return _save(fig, os.path.join(res.dir, "path.png"))


_OK_STATUS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
FAILED_COLOR = "tab:red"


def _log_worthy(values, decades=1.5):
    """True when the positive finite values span more than `decades`."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    return v.size >= 2 and math.log10(v.max() / v.min()) > decades


def plot_run_solves(res):
    import matplotlib.pyplot as plt
    import numpy as np
    sv = res.tables.get("solves")
    if sv is None or len(sv) == 0:
        return None
    t = sv.col("t")
    wall = sv.col("solve_wall_s") * 1e3 if sv.has("solve_wall_s") else np.full(len(t), np.nan)
    ev = sv.col("eval_wall_s") * 1e3 if sv.has("eval_wall_s") else None
    it = sv.col("iterations") if sv.has("iterations") else np.full(len(t), np.nan)
    status = sv.strings("status") if sv.has("status") else [""] * len(t)
    bad = np.array([s not in _OK_STATUS for s in status])
    good = ~bad
    width = 0.8 * (np.median(np.diff(t)) if len(t) > 1 else 0.1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(12, 6.5), sharex=True, layout="constrained")
    log = _log_worthy(wall)
    if log:
        a1.set_yscale("log")
    a1.bar(t[good], wall[good], width=width, color="tab:blue", alpha=0.8,
           label="solve wall time")
    if bad.any():
        a1.bar(t[bad], wall[bad], width=width, color=FAILED_COLOR, alpha=0.8,
               label="failed solve (%d)" % int(bad.sum()))
    if ev is not None:
        a1.bar(t, ev, width=width * 0.5, color="tab:green", alpha=0.9,
               label="of which derivative evaluation")
    if np.isfinite(wall).any():
        med = float(np.nanmedian(wall))
        a1.axhline(med, color="0.3", ls="--", lw=1, label="median %.3g ms" % med)
    dt = res.section("controller").get("dt")
    if isinstance(dt, (int, float)) and dt > 0 and np.isfinite(wall).any():
        if dt * 1e3 <= 3 * np.nanmax(wall):
            a1.axhline(dt * 1e3, color="k", ls=":", lw=1.4,
                       label="sample period %g ms (real-time limit)" % (dt * 1e3))
        else:
            a1.set_title("every solve well inside the %g ms sample period" % (dt * 1e3),
                         fontsize=8, loc="left", color="0.3")
    a1.set_ylabel("solve time [ms]" + (" (log)" if log else ""))
    if log:
        pos = wall[np.isfinite(wall) & (wall > 0)]
        if ev is not None:
            pos = np.concatenate([pos, ev[np.isfinite(ev) & (ev > 0)]])
        a1.set_ylim(bottom=10 ** math.floor(math.log10(pos.min())))
    else:
        a1.set_ylim(bottom=0)
    a1.grid(True, axis="y", alpha=0.3)
    _legend_right(a1)
    a2.bar(t[good], it[good], width=width, color="tab:purple", alpha=0.8, label="Ipopt iterations")
    if bad.any():
        a2.bar(t[bad], it[bad], width=width, color=FAILED_COLOR, alpha=0.8,
               label="failed solve (%d)" % int(bad.sum()))
        a2.plot(t[bad], np.zeros(int(bad.sum())), ls="none", marker="x", color=FAILED_COLOR,
                ms=6, clip_on=False, zorder=3)
    a2.set_ylabel("iterations")
    a2.set_xlabel("t [s] (controller sample)")
    a2.set_ylim(bottom=0)
    a2.yaxis.get_major_locator().set_params(integer=True)
    a2.grid(True, axis="y", alpha=0.3)
    _legend_right(a2)
    st = (res.summary.get("solves") or {})
    sub = "%d solves, %d failed" % (len(t), int(bad.sum()))
    if isinstance(st.get("fallbacks"), int) and st["fallbacks"]:
        sub += " (%d fallbacks applied)" % st["fallbacks"]
    if isinstance((st.get("iterations") or {}).get("mean"), (int, float)):
        sub += ", mean %.2f iterations" % st["iterations"]["mean"]
    fig.suptitle("%s\nNLP solves per sample: %s" % (res.title(), sub), fontsize=11)
    return _save(fig, os.path.join(res.dir, "solves.png"))


def plot_run_plans(res):
    """Every solve's predicted state trajectory (plans.csv) from its solve time,
    over the realised trajectory; failed solves' plans in the failed colour."""
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import LineCollection
    pl = res.tables.get("plans")
    if pl is None or len(pl) == 0:
        return None
    if not (pl.has("t_solve") and pl.has("t")):
        raise ResultsError("%s: expected columns t_solve and t" % pl.path)
    tr = res.tables["trajectory"]
    states = [s for s in res.states if pl.has(s)]
    if not states:
        return None
    ts = pl.col("t_solve")
    starts = np.flatnonzero(np.r_[True, ts[1:] != ts[:-1]])
    groups = [(int(a), int(b)) for a, b in zip(starts, np.r_[starts[1:], len(ts)])]
    failed_at = []
    sv = res.tables.get("solves")
    if sv is not None and sv.has("status") and len(sv):
        st, stt = sv.col("t"), sv.strings("status")
        failed_at = [st[k] for k in range(len(st)) if stt[k] not in _OK_STATUS]
    def failed(t0):
        return any(abs(t0 - f) <= 1e-9 * max(1.0, abs(t0)) for f in failed_at)
    cmap = plt.get_cmap("viridis")
    t_lo, t_hi = float(ts.min()), float(ts.max())
    span = max(t_hi - t_lo, 1e-12)
    n = len(states)
    fig, axes, grid, where = _axes_grid(states, height=1.75 if n >= 12 else 2.1)
    thin = 0.8 if len(groups) <= 100 else 0.5
    n_failed = sum(1 for a, _ in groups if failed(ts[a]))
    for name, ax in zip(states, axes):
        segs, colors = [], []
        fsegs = []
        for a, b in groups:
            seg = np.column_stack([pl.col("t")[a:b], pl.col(name)[a:b]])
            seg = seg[np.all(np.isfinite(seg), axis=1)]
            if len(seg) < 2:
                continue
            if failed(ts[a]):
                fsegs.append(seg)
            else:
                segs.append(seg)
                colors.append(cmap((ts[a] - t_lo) / span))
        ax.plot(tr.col("t"), tr.col(name), color="0.15", lw=2.2, alpha=0.6, label="realised",
                zorder=1)
        if tr.has("ref_" + name):
            ax.plot(tr.col("t"), tr.col("ref_" + name), color="tab:orange", lw=1.2, ls="--",
                    label="reference", zorder=1)
        if segs:
            ax.add_collection(LineCollection(segs, colors=colors, linewidths=thin, zorder=2))
        if fsegs:
            ax.add_collection(LineCollection(fsegs, colors=FAILED_COLOR, linewidths=thin,
                                             linestyles="--", zorder=3))
        x0 = np.array([[pl.col("t")[a], pl.col(name)[a]] for a, _ in groups])
        ax.plot(x0[:, 0], x0[:, 1], ls="none", marker="o", ms=2.2, color="k", zorder=4,
                label="solve start (state at $t_{solve}$)")
        ax.autoscale_view()
        ax.set_ylabel(res.names.label(name))
        ax.grid(True, alpha=0.3)
    for ax in _bottom_axes(grid, where, n):
        ax.set_xlabel("t [s]")
    hs, ls = _collect_legend(axes)
    from matplotlib.lines import Line2D
    hs.append(Line2D([], [], color=cmap(0.5), lw=1.2))
    ls.append("predicted horizon\n(colour: solve time)")
    if n_failed:
        hs.append(Line2D([], [], color=FAILED_COLOR, lw=1.2, ls="--"))
        ls.append("failed solve's plan (%d)" % n_failed)
    top = _top_right(axes, where)
    _legend_right(top, hs, ls)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(t_lo, t_hi))
    fig.colorbar(sm, ax=list(grid.ravel()), location="bottom", shrink=0.4, aspect=50, pad=0.01,
                 label="solve time $t_{solve}$ [s] (colour of a predicted horizon)")
    fig.suptitle("%s\npredicted horizons of %d solves over the realised trajectory"
                 % (res.title(), len(groups)), fontsize=11)
    return _save(fig, os.path.join(res.dir, "plans.png"))


def _goal_error_text(info, name, fmt):
    """", ends E unit from goal" for one state of a replay's summary (goal_error
    per state with goal_error_units), or "" when the summary has none."""
    e = (info.get("goal_error") or {}).get(name)
    if not isinstance(e, (int, float)):
        return ""
    unit = (info.get("goal_error_units") or {}).get(name, "")
    return (", ends " + fmt + "%s from goal") % (e, " " + unit if unit else "")


def _replay_info(res, key):
    r = (res.summary.get("replays") or {}).get(key) or {}
    return r if isinstance(r, dict) else {}


def plot_trajopt_states(res):
    import numpy as np
    plan = res.tables.get("plan")
    ol, st = res.tables.get("open_loop"), res.tables.get("stabilized")
    replay = st if st is not None else ol
    tro = res.section("trajopt")
    n = len(res.states)
    fig, axes, grid, where = _axes_grid(res.states, height=2.6, legend_room=0)
    goal = _bounds(tro, "x_goal", n)
    tf = tro.get("tf", res.summary.get("tf"))
    handles = {}
    for k, (name, ax) in enumerate(zip(res.states, axes)):
        keep = []  # the values the axes are fitted to
        if replay is not None and replay.has("ref_" + name):
            h, = ax.plot(replay.col("t"), replay.col("ref_" + name), color="k", lw=1.0,
                         label="plan (interpolated)")
            handles.setdefault("plan", h)
            keep.append(replay.col("ref_" + name))
        if plan is not None and plan.has(name):
            h, = ax.plot(plan.col("t"), plan.col(name), "o", color="k", ms=3.5, mfc="white",
                         label="plan knots (N = %s)" % tro.get("N", len(plan) - 1))
            handles.setdefault("knots", h)
            keep.append(plan.col(name))
        if st is not None and st.has(name):
            e = _goal_error_text(_replay_info(res, "stabilized"), name, "%.2g")
            h, = ax.plot(st.col("t"), st.col(name), color="tab:blue", lw=1.8,
                         label="stabilized (finite-horizon LQR)" + e)
            handles.setdefault("st", h)
            keep.append(st.col(name))
        if ol is not None and ol.has(name):
            e = _goal_error_text(_replay_info(res, "open_loop"), name, "%.3g")
            h, = ax.plot(ol.col("t"), ol.col(name), color="tab:red", lw=1.4, ls="--",
                         label="open loop" + e)
            handles.setdefault("ol", h)
        if goal[k] is not None:
            h = ax.axhline(goal[k], color="tab:green", ls=":", lw=1.3, label="goal")
            handles.setdefault("goal", h)
        if isinstance(tf, (int, float)):
            h = ax.axvline(tf, color="0.5", ls=":", lw=1, label="end of plan $t_f$ = %g s" % tf)
            handles.setdefault("tf", h)
        if keep:
            vals = np.concatenate([v[np.isfinite(v)] for v in keep] + [np.array([g for g in goal[k:k + 1] if g is not None])])
            if vals.size:
                lo, hi = float(vals.min()), float(vals.max())
                pad = max(0.12 * (hi - lo), 0.1)
                ax.set_ylim(lo - pad, hi + pad)
                if ol is not None and ol.has(name):
                    y = ol.col(name)
                    out = np.nonzero((y < lo - pad) | (y > hi + pad) | ~np.isfinite(y))[0]
                    if out.size:
                        ax.set_title("open loop leaves the axes at t = %.2f s (reaches %.3g)"
                                     % (ol.col("t")[out[0]], y[np.nanargmax(np.abs(y))]),
                                     fontsize=8, color="tab:red", loc="right")
        ax.set_ylabel(res.names.label(name))
        words = res.names.words(name)
        if words:
            ax.set_title(words, fontsize=9, loc="left", color="0.3")
        ax.grid(True, alpha=0.3)
    for ax in _bottom_axes(grid, where, n):
        ax.set_xlabel("t [s]")
    order = [handles[k] for k in ("knots", "plan", "ol", "st", "goal", "tf") if k in handles]
    rows = (len(order) + 2) // 3
    height = fig.get_size_inches()[1]
    room = min(0.3, (0.22 * rows + 0.15) / height)
    fig.legend(order, [h.get_label() for h in order], loc="lower center", ncol=3, fontsize=8,
               bbox_to_anchor=(0.5, 0.0))
    fig.get_layout_engine().set(rect=(0, room, 1, 1 - room))
    s = (res.summary.get("solve") or {})
    sub = "planned vs open-loop vs stabilized"
    if s:
        sub += "; Ipopt %s, %s iterations" % (s.get("status", "?"), s.get("iterations", "?"))
    fig.suptitle("%s\n%s" % (res.title(), sub), fontsize=11)
    return _save(fig, os.path.join(res.dir, "trajopt_states.png"))


def plot_trajopt_controls(res):
    import matplotlib.pyplot as plt
    plan = res.tables.get("plan")
    ol, st = res.tables.get("open_loop"), res.tables.get("stabilized")
    tro = res.section("trajopt")
    n = len(res.controls)
    if n == 0:
        return None
    fig, axs = plt.subplots(n, 1, figsize=(12, 3.6 * n + 1.2), sharex=True, squeeze=False,
                            layout="constrained")
    lo, hi = _bounds(tro, "u_lower", n), _bounds(tro, "u_upper", n)
    hold = "steps-post" if tro.get("control_hold") == "zero_order" else "default"
    tf = tro.get("tf", res.summary.get("tf"))
    for k, name in enumerate(res.controls):
        ax = axs[k, 0]
        if plan is not None and plan.has(name):
            ax.plot(plan.col("t"), plan.col(name), color="k", lw=1.0, drawstyle=hold, marker="o",
                    ms=3.5, mfc="white", label="plan (knots, %s hold)"
                    % ("zero-order" if hold != "default" else "linear"))
        if ol is not None and ol.has(name):
            ax.plot(ol.col("t"), ol.col(name), color="tab:red", ls="--", lw=1.4,
                    label="open loop (applied)")
        if st is not None and st.has(name):
            ax.plot(st.col("t"), st.col(name), color="tab:blue", lw=1.6,
                    label="stabilized: plan + LQR feedback")
        if lo[k] is not None:
            ax.axhline(lo[k], color="0.3", ls=":", lw=1, alpha=0.7, label="lower bound %g" % lo[k])
        if hi[k] is not None:
            ax.axhline(hi[k], color="0.3", ls="-.", lw=1, alpha=0.7, label="upper bound %g" % hi[k])
        if isinstance(tf, (int, float)):
            ax.axvline(tf, color="0.5", ls=":", lw=1, label="$t_f$ = %g s" % tf)
        ax.set_ylabel(res.names.label(name))
        words = res.names.words(name)
        if words:
            ax.set_title(words, fontsize=9, loc="left", color="0.3")
        ax.grid(True, alpha=0.3)
        _legend_right(ax)
    axs[-1, 0].set_xlabel("t [s]")
    fig.suptitle("%s\nplanned vs applied controls" % res.title(), fontsize=11)
    return _save(fig, os.path.join(res.dir, "trajopt_controls.png"))


# --------------------------------------------------------------------------
# Sweeps: sweep.csv holds one row per point: point, the swept keys, status,
# exit_code, samples, solves, failures, solve_median_s, ..., position_rmse_m
# (empty without positions), rmse_<state>... (units in sweep.json's rmse_units)

STATUS_COLORS = {"ok": "tab:green", "degraded": "tab:orange", "failed": FAILED_COLOR}
OTHER_STATUS_COLOR = "0.5"


def _swept_keys(res, table):
    meta = _read_json(os.path.join(res.dir, "sweep.json"))
    keys = [g.get("path") for g in (meta.get("grids") or []) if isinstance(g, dict)]
    sampling = meta.get("sampling") if isinstance(meta.get("sampling"), dict) else {}
    keys += [v.get("path") for v in (sampling.get("varies") or []) if isinstance(v, dict)]
    keys = [k for k in keys if isinstance(k, str) and table.has(k)]
    if keys:
        return keys
    if not table.has("status"):
        raise ResultsError("%s: no status column (and no sweep.json naming the swept keys)"
                           % table.path)
    start = 1 if table.header[0] == "point" else 0
    keys = [k for k in table.header[start:table.index["status"]]
            if k not in ("sample", "simulation.seed")]
    if not keys:
        raise ResultsError("%s: no swept-key columns before status" % table.path)
    return keys


def _axis_values(strings):
    """(x positions, tick labels or None): numbers as they are, anything else
    (vectors, names) as categories in order of first appearance."""
    import numpy as np
    nums = [_to_float(s) for s in strings]
    if all(math.isfinite(v) for v in nums):
        return np.array(nums), None
    cats = []
    for s in strings:
        if s not in cats:
            cats.append(s)
    return np.array([float(cats.index(s)) for s in strings]), cats


def plot_sweep(res):
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    sw = res.tables["sweep"]
    keys = _swept_keys(res, sw)
    status = sw.strings("status") if sw.has("status") else ["?"] * len(sw)
    colors = [STATUS_COLORS.get(s, OTHER_STATUS_COLOR) for s in status]
    metrics = []
    import numpy as np  # noqa: F811
    def has_values(col):
        return sw.has(col) and bool(np.isfinite(sw.col(col)).any())
    units = _read_json(os.path.join(res.dir, "sweep.json")).get("rmse_units") or {}
    if has_values("position_rmse_m"):
        # One figure in one unit: the RMS distance to the reference [m].
        metrics.append(("position RMSE [m]", ["position_rmse_m"], 1.0))
    else:
        # No positions: each state's RMSE in its own panel and unit (never
        # mixed units on one axis), for the first four states.
        state_cols = [h for h in sw.header if h.startswith("rmse_") and has_values(h)]
        for col in state_cols[:4]:
            unit = units.get(col)
            metrics.append(("RMSE of %s%s" % (col[len("rmse_"):], " [%s]" % unit if unit else ""),
                            [col], 1.0))
        if not state_cols:  # sweeps written before the per-state columns
            old = [h for h in sw.header if h.startswith("tracking_rmse")]
            if old:
                metrics.append(("tracking RMSE", old, 1.0))
    if sw.has("solve_median_s"):
        metrics.append(("median solve time [ms]", ["solve_median_s"], 1e3))
    if sw.has("failures"):
        metrics.append(("failed solves", ["failures"], 1.0))
    if not metrics:
        raise ResultsError("%s: none of position_rmse_m, rmse_<state>, solve_median_s, failures"
                           % sw.path)
    fig, axs = plt.subplots(len(keys), len(metrics), squeeze=False, layout="constrained",
                            figsize=(4.6 * len(metrics) + 2.6, 3.3 * len(keys) + 1.2))
    markers = ["o", "s", "^", "D", "v", "P", "X"]
    meta = _read_json(os.path.join(res.dir, "sweep.json"))
    sampling = meta.get("sampling") if isinstance(meta.get("sampling"), dict) else {}
    varied = [v.get("path") for v in (sampling.get("varies") or []) if isinstance(v, dict)]
    for r, key in enumerate(keys):
        x, cats = _axis_values(sw.strings(key))
        # Lines join the points that share the other grid keys' values; drawn
        # values are random, so they neither group nor join points.
        others = [k for k in keys if k != key and k not in varied]
        group = [tuple(sw.strings(k)[i] for k in others) for i in range(len(sw))]
        gids = sorted(set(group), key=group.index)
        for c, (title, cols, scale) in enumerate(metrics):
            ax = axs[r, c]
            allv = []
            for j, colname in enumerate(cols):
                y = sw.col(colname) * scale
                allv.append(y)
                mk = markers[j % len(markers)]
                for gi, g in enumerate(gids):
                    idx = np.array([i for i in range(len(sw)) if group[i] == g])
                    idx = idx[np.argsort(x[idx], kind="stable")]
                    ok = idx[np.isfinite(y[idx])]
                    lab = None
                    if len(cols) > 1 and gi == 0:
                        lab = colname
                    if len(ok) > 1 and not varied:
                        ax.plot(x[ok], y[ok], color="0.6", lw=0.9, zorder=1,
                                ls=["-", "--", ":", "-."][gi % 4])
                    ax.scatter(x[ok], y[ok], c=[colors[i] for i in ok], marker=mk, s=36,
                               edgecolors="k", linewidths=0.5, zorder=3, label=lab)
                    miss = [i for i in idx if not np.isfinite(y[i])]
                    if miss:  # no value (a point that failed or is missing): at the bottom
                        ax.scatter(x[miss], [0.0] * len(miss), c=[colors[i] for i in miss],
                                   marker="x", s=40, zorder=3,
                                   transform=ax.get_xaxis_transform(), clip_on=False)
            vals = np.concatenate(allv)
            if "solve" in title and _log_worthy(vals):
                ax.set_yscale("log")
                ax.set_ylabel(title + " (log)")
            else:
                ax.set_ylabel(title)
                fin = vals[np.isfinite(vals)]
                if fin.size and fin.min() >= 0:
                    top = fin.max() * 1.1
                    if "failed" in title:
                        top = max(top, 1.0)
                    top = top if top > 0 else 1.0
                    ax.set_ylim(-0.05 * top, top)
            if "failed" in title:
                ax.yaxis.get_major_locator().set_params(integer=True)
            if cats is not None:
                ax.set_xticks(range(len(cats)))
                ax.set_xticklabels(cats, rotation=30 if max(len(s) for s in cats) > 6 else 0,
                                   ha="right" if max(len(s) for s in cats) > 6 else "center",
                                   fontsize=8)
                ax.set_xlim(-0.5, len(cats) - 0.5)
            ax.set_xlabel(key)
            ax.grid(True, alpha=0.3)
            if len(cols) > 1:
                ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.22),
                          framealpha=0.9, ncol=2)
        # one legend per row, right of it: the status colours (first row) and
        # what the lines join (the values of the other swept keys)
        hs, ls = [], []
        if r == 0:
            seen = [s for s in ["ok", "degraded", "failed"] if s in status]
            seen += sorted(set(s for s in status if s not in STATUS_COLORS))
            for s in seen:
                hs.append(Line2D([], [], ls="none", marker="o", mfc=STATUS_COLORS.get(
                    s, OTHER_STATUS_COLOR), mec="k", mew=0.5, ms=7))
                ls.append("%s (%d)" % (s, status.count(s)))
        if others and len(gids) > 1:
            for gi, g in enumerate(gids):
                hs.append(Line2D([], [], color="0.6", ls=["-", "--", ":", "-."][gi % 4]))
                ls.append(", ".join("%s=%s" % kv for kv in zip(others, g)))
        _legend_right(axs[r, -1], hs, ls)
    name = os.path.basename(os.path.normpath(res.dir))
    meta = _read_json(os.path.join(res.dir, "sweep.json"))
    if isinstance(meta.get("scenario"), str):
        name = "%s (%s)" % (name, os.path.basename(meta["scenario"]))
    fig.suptitle("sweep %s: %d points over %s\npoints coloured by run status; a cross on the x "
                 "axis: a point without that value"
                 % (name, len(sw), ", ".join(keys)), fontsize=11)
    return _save(fig, os.path.join(res.dir, "sweep.png"))
# Monte Carlo sweeps (sweep.json has "sampling"): the envelope of the
# points' trajectories and the distribution of their figures.

ENVELOPE_COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan"]


def _envelope_states(header):
    states = [h for h in header if h != "t" and not h.startswith(("ref_", "meas_", "est_"))]
    for group in (["x", "y", "z"], ["x", "y"]):
        if all(g in states for g in group):
            return group
    return states[:3]


def plot_montecarlo(res):
    """montecarlo.png: per plotted state, the median over the points at each
    time, the p5-p95 band and the min-max band (type-7 percentiles, like
    sweep.json), with the reference; histograms of position RMSE (or the
    first state's RMSE), median and longest solve time per point. Points
    without a trajectory (invalid, missing) are left out and counted."""
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Patch
    from matplotlib.lines import Line2D
    meta = _read_json(os.path.join(res.dir, "sweep.json"))
    sampling = meta.get("sampling")
    if not isinstance(sampling, dict):
        return None
    sw = res.tables["sweep"]
    if not sw.has("point"):
        raise ResultsError("%s: no point column" % sw.path)
    labels = sw.strings("point")
    grids = [g.get("path") for g in (meta.get("grids") or []) if isinstance(g, dict)]
    grids = [g for g in grids if isinstance(g, str) and sw.has(g)]
    group_of = [tuple(sw.strings(g)[i] for g in grids) for i in range(len(sw))]
    groups = sorted(set(group_of), key=group_of.index)
    # The trajectories, on the first one's time grid (a point that ended
    # early has no value after its end).
    trajs, t_ref, ref, states = {}, None, {}, None
    for i, lab in enumerate(labels):
        path = os.path.join(res.dir, lab, "trajectory.csv")
        if not os.path.isfile(path):
            continue
        try:
            tab = Table(path)
        except ResultsError as e:
            sys.stderr.write("plot.py: warning: %s (left out)\n" % e)
            continue
        if len(tab) == 0 or not tab.has("t"):
            continue
        if states is None:
            states = _envelope_states(tab.header)
            t_ref = tab.col("t")
            ref = {s_: tab.col("ref_" + s_) for s_ in states if tab.has("ref_" + s_)}
        if not all(tab.has(s_) for s_ in states):
            continue
        t = tab.col("t")
        trajs[i] = {s_: np.interp(t_ref, t, tab.col(s_), right=np.nan) for s_ in states}
    if not trajs:
        raise ResultsError("%s: no point has a trajectory.csv to draw an envelope from" % res.dir)
    first = labels[min(trajs)]
    point_summary = _read_json(os.path.join(res.dir, first, "summary.json"))
    names = Names(str(point_summary.get("plant") or res.plant or ""), states,
                  point_summary.get("units"))
    # Histograms: the figures sweep.json summarises.
    rmse_col = "position_rmse_m" if sw.has("position_rmse_m") and np.isfinite(
        sw.col("position_rmse_m")).any() else next(
        (h for h in sw.header if h.startswith("rmse_") and np.isfinite(sw.col(h)).any()), None)
    units = meta.get("rmse_units") or {}
    hists = []
    if rmse_col:
        unit = "m" if rmse_col == "position_rmse_m" else units.get(rmse_col, "")
        what = "position RMSE" if rmse_col == "position_rmse_m" else "RMSE of " + rmse_col[5:]
        hists.append((rmse_col, "%s%s" % (what, " [%s]" % unit if unit else ""), 1.0))
    for col, title in (("solve_median_s", "median solve time per point [ms]"),
                       ("solve_max_s", "longest solve per point [ms]")):
        if sw.has(col) and np.isfinite(sw.col(col)).any():
            hists.append((col, title, 1e3))
    status = sw.strings("status") if sw.has("status") else ["?"] * len(sw)
    completed = [s_ in ("ok", "degraded") for s_ in status]

    rows = max(len(states), len(hists))
    fig, axs = plt.subplots(rows, 2, squeeze=False, layout="constrained",
                            figsize=(13.5, 2.6 * rows + 1.4),
                            gridspec_kw={"width_ratios": [1.6, 1.0]})
    for r in range(rows):
        if r >= len(states):
            axs[r, 0].set_visible(False)
        if r >= len(hists):
            axs[r, 1].set_visible(False)
    single = len(groups) == 1
    for k, st in enumerate(states):
        ax = axs[k, 0]
        handles, texts = [], []
        for gi, g in enumerate(groups):
            members = [i for i in trajs if group_of[i] == g]
            if not members:
                continue
            color = ENVELOPE_COLORS[gi % len(ENVELOPE_COLORS)]
            Y = np.array([trajs[i][st] for i in members])
            with np.errstate(all="ignore"):
                import warnings
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    lo, hi = np.nanmin(Y, axis=0), np.nanmax(Y, axis=0)
                    p5, p50, p95 = (np.nanpercentile(Y, q, axis=0) for q in (5, 50, 95))
            name = ", ".join("%s=%s" % kv for kv in zip(grids, g))
            if single:
                ax.fill_between(t_ref, lo, hi, color=color, alpha=0.15, lw=0)
                handles.append(Patch(color=color, alpha=0.15))
                texts.append("min-max (%d points)" % len(members))
            ax.fill_between(t_ref, p5, p95, color=color, alpha=0.35, lw=0)
            ax.plot(t_ref, p50, color=color, lw=1.4)
            handles += [Patch(color=color, alpha=0.35), Line2D([], [], color=color, lw=1.4)]
            texts += ["p5-p95" + ("" if single else " " + name),
                      "median" + ("" if single else " " + name + " (%d)" % len(members))]
        if st in ref:
            ax.plot(t_ref, ref[st], color="k", lw=1.0, ls="--")
            handles.append(Line2D([], [], color="k", lw=1.0, ls="--"))
            texts.append("reference")
        ax.set_ylabel(names.label(st))
        ax.grid(True, alpha=0.3)
        _legend_right(ax, handles, texts, fontsize=7)
        if k == len(states) - 1:
            ax.set_xlabel("t [s]")
    for k, (col, title, scale) in enumerate(hists):
        ax = axs[k, 1]
        v = sw.col(col) * scale
        handles, texts = [], []
        data = []
        for gi, g in enumerate(groups):
            sel = np.array([completed[i] and group_of[i] == g and np.isfinite(v[i])
                            for i in range(len(sw))])
            data.append(v[sel])
        fin = np.concatenate(data) if data else np.array([])
        if fin.size:
            bins = np.histogram_bin_edges(fin, bins=min(30, max(5, int(np.sqrt(fin.size)))))
            for gi, g in enumerate(groups):
                color = ENVELOPE_COLORS[gi % len(ENVELOPE_COLORS)]
                if data[gi].size:
                    ax.hist(data[gi], bins=bins, color=color, alpha=0.75 if single else 0.5,
                            edgecolor="k", linewidth=0.3)
                    handles.append(Patch(facecolor=color, alpha=0.75 if single else 0.5))
                    name = ", ".join("%s=%s" % kv for kv in zip(grids, g))
                    texts.append("%s%d points" % (name + ": " if name else "", data[gi].size))
            p50 = float(np.percentile(fin, 50))
            ax.axvline(p50, color="k", lw=1.0, ls=":")
            handles.append(Line2D([], [], color="k", lw=1.0, ls=":"))
            texts.append("median %.3g" % p50)
        ax.set_xlabel(title)
        ax.set_ylabel("points")
        ax.yaxis.get_major_locator().set_params(integer=True)
        ax.grid(True, alpha=0.3)
        _legend_right(ax, handles, texts, fontsize=7)
    name = os.path.basename(os.path.normpath(res.dir))
    if isinstance(meta.get("scenario"), str):
        name = "%s (%s)" % (name, os.path.basename(meta["scenario"]))
    varies = ", ".join("%s ~ %s" % (v.get("path"), v.get("distribution"))
                       for v in (sampling.get("varies") or []) if isinstance(v, dict))
    left_out = len(sw) - len(trajs)
    fig.suptitle("Monte Carlo %s: %d samples, seed %s%s%s\ntrajectories of %d of %d points%s; "
                 "histograms over the points that completed (ok or degraded)"
                 % (name, sampling.get("samples", 0), sampling.get("seed"),
                    "; " + varies if varies else "",
                    "; %d grid points" % len(groups) if not single else "",
                    len(trajs), len(sw),
                    " (%d without a trajectory left out)" % left_out if left_out else ""),
                 fontsize=10)
    return _save(fig, os.path.join(res.dir, "montecarlo.png"))


# --------------------------------------------------------------------------
# Animations: one self-contained HTML file, data as JSON, drawn by the script
# below into the inline <svg>; no external resources of any kind.

def _round(v):
    return float("%.5g" % v)


def _track(table, label, states, controls, ref=True):
    import numpy as np
    t = table.col("t")
    cols = [table.col(s) for s in states]
    finite = np.all(np.isfinite(np.vstack([t] + cols)), axis=0)
    bad = np.nonzero(~finite)[0]
    n = int(bad[0]) if bad.size else len(t)  # stop at the first non-finite row
    tr = {"label": label, "t": [_round(v) for v in t[:n]],
          "x": {s: [_round(v) for v in table.col(s)[:n]] for s in states},
          "u": {c: [_round(v) if math.isfinite(v) else 0.0 for v in table.col(c)[:n]]
                for c in controls if table.has(c)}, "r": None}
    if ref and all(table.has("ref_" + s) for s in states):
        r = {s: table.col("ref_" + s)[:n] for s in states}
        if all(np.all(np.isfinite(v)) for v in r.values()):
            tr["r"] = {s: [_round(x) for x in v] for s, v in r.items()}
    return tr


def _param(res, key, default):
    v = res.params.get(key)
    return float(v) if isinstance(v, (int, float)) else default


# The states each drawing below reads (by name); a plant not listed here, or
# results without these columns, get no animation.
ANIMATED = {"quadcopter": ("x", "y", "z", "phi", "theta", "psi"), "acrobot": ("q1", "q2"),
            "pendulum": ("theta", "omega"), "planar_quadrotor": ("x", "y", "theta")}


def animation_data(res):
    if res.plant not in ANIMATED or not all(s in res.states for s in ANIMATED[res.plant]):
        return None
    states, controls = res.states, res.controls
    tracks = []
    if "run" in res.kinds:
        tracks.append(_track(res.tables["trajectory"], "simulation", states, controls))
    else:
        if "open_loop" in res.tables:
            tracks.append(_track(res.tables["open_loop"], "open loop (plan replayed)", states, controls))
        if "stabilized" in res.tables:
            tracks.append(_track(res.tables["stabilized"], "stabilized (finite-horizon LQR)", states, controls))
        if not tracks and "plan" in res.tables:
            tracks.append(_track(res.tables["plan"], "plan (knots)", states, controls, ref=False))
    tracks = [t for t in tracks if t["t"]]
    if not tracks:
        return None
    plant = {"kind": res.plant}
    if res.plant == "quadcopter":
        plant.update(arm=0.2, az=-55.0, el=22.0)
        lim = {"x": [-2.5, 2.5], "y": [-2.5, 2.5], "z": [-1.5, 1.5]}  # the reference's limits
        for tr in tracks:
            for src in (tr["x"], tr["r"] or {}):
                for a in ("x", "y", "z"):
                    if a in src and src[a]:
                        lo, hi = min(src[a]) - 0.3, max(src[a]) + 0.3  # widen only when needed
                        lim[a] = [min(lim[a][0], math.floor(2 * lo) / 2),
                                  max(lim[a][1], math.ceil(2 * hi) / 2)]
        plant["lim"] = lim
    elif res.plant == "acrobot":
        plant.update(l1=_param(res, "l1", 1.0))
        lc2 = _param(res, "lc2", None) if "lc2" in res.params else None
        plant["l2"] = 2.0 * lc2 if lc2 and lc2 > 0 else 2.0  # reference animate_acrobot: l2 = 2
    elif res.plant == "pendulum":
        plant.update(L=_param(res, "L", 1.0))
    elif res.plant == "planar_quadrotor":
        plant.update(r=_param(res, "r", 0.5), m=_param(res, "m", 1.0), g=_param(res, "g", 9.81))
        xs = [v for tr in tracks for v in tr["x"]["x"] + (tr["r"]["x"] if tr["r"] else [])]
        ys = [v for tr in tracks for v in tr["x"]["y"] + (tr["r"]["y"] if tr["r"] else [])]
        m = plant["r"] + 0.6
        plant["lim"] = {"x": [min(xs) - m, max(xs) + m], "y": [min(ys) - m, max(ys) + m]}
    t0 = min(tr["t"][0] for tr in tracks)
    t1 = max(tr["t"][-1] for tr in tracks)
    span = max(t1 - t0, 1e-9)
    speeds = [0.05, 0.1, 0.25, 0.5, 1.0, 2.0]
    speed = max([s for s in speeds if s <= max(0.05, min(1.0, span / 4.0))] or [0.05])
    extra = {}
    if "trajopt" in res.kinds:
        extra["tf"] = res.section("trajopt").get("tf")
    return {"title": res.name, "subtitle": res.title(), "plant": plant, "tracks": tracks,
            "t0": t0, "t1": t1, "speed": speed, "speeds": speeds, **extra}


_HTML = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>%(title)s</title>
<style>
body { font-family: sans-serif; margin: 16px; color: #222; background: #fafafa; }
h1 { font-size: 18px; margin: 0 0 2px 0; }
p.sub { margin: 0 0 10px 0; color: #555; font-size: 13px; }
#scene { background: #fff; border: 1px solid #ccc; max-width: 100%%; height: auto; display: block;
         touch-action: none; user-select: none; }
.controls { margin: 8px 0; font-size: 13px; display: flex; gap: 12px; align-items: center; flex-wrap: wrap; }
.controls input[type=range] { width: 320px; }
#clock { font-family: monospace; min-width: 120px; display: inline-block; }
p.note { color: #666; font-size: 12px; max-width: 900px; }
</style>
</head>
<body>
<h1>%(title)s</h1>
<p class="sub">%(subtitle)s</p>
<svg id="scene" width="%(width)d" height="%(height)d" viewBox="0 0 %(width)d %(height)d" role="img" aria-label="%(title)s animation"></svg>
<div class="controls">
<button id="play" type="button">Pause</button>
<input id="slider" type="range" min="0" max="1000" value="0" aria-label="time">
<span id="clock">t = 0.00 s</span>
<label>speed <select id="speed"></select></label>
<label><input id="loop" type="checkbox" checked> loop</label>
%(extra_controls)s
</div>
<p class="note">%(note)s</p>
<script type="application/json" id="nmpc-data">%(data)s</script>
<script>
%(script)s
</script>
</body>
</html>
"""

_SCRIPT = r"""
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('nmpc-data').textContent);
  var svg = document.getElementById('scene');
  var NS = svg.namespaceURI;  // the SVG namespace, from the inline <svg> itself
  var W = D.width, H = D.height, P = D.plant;
  var COLORS = ['#d62728', '#2ca02c', '#1f77b4', '#c000c0'];  // r, g, b, m

  function mk(tag, attrs, parent, text) {
    var e = document.createElementNS(NS, tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    (parent || svg).appendChild(e);
    return e;
  }
  function clear(e) { while (e.firstChild) e.removeChild(e.firstChild); }
  function n1(v) { return (Math.round(v * 10) / 10).toString(); }
  function pts(list) { return list.map(function (p) { return n1(p[0]) + ',' + n1(p[1]); }).join(' '); }
  function fmt(v, d) { return (v >= 0 ? ' ' : '') + v.toFixed(d === undefined ? 3 : d); }

  function locate(ts, t) {
    var n = ts.length;
    if (n < 2 || t <= ts[0]) return {i: 0, f: 0};
    if (t >= ts[n - 1]) return {i: n - 1, f: 0};
    var lo = 0, hi = n - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid; }
    var span = ts[hi] - ts[lo];
    return {i: lo, f: span > 0 ? (t - ts[lo]) / span : 0};
  }
  function lerp(col, loc) { var a = col[loc.i]; return loc.f > 0 ? a + (col[loc.i + 1] - a) * loc.f : a; }
  function sample(track, t) {
    var loc = locate(track.t, t), s = {x: {}, r: null, u: {}, i: loc.i, loc: loc}, k;
    for (k in track.x) s.x[k] = lerp(track.x[k], loc);
    if (track.r) { s.r = {}; for (k in track.r) s.r[k] = lerp(track.r[k], loc); }
    for (k in track.u) s.u[k] = track.u[k][loc.i];  // zero-order hold
    return s;
  }
  // Points of a track from row i0 up to the sampled time (inclusive), mapped.
  function trail(track, cols, t, i0, map) {
    var loc = locate(track.t, t), out = [], i;
    for (i = Math.max(0, i0); i <= loc.i; i++) out.push(map(cols.map(function (c) { return track.x[c][i]; })));
    if (loc.f > 0) out.push(map(cols.map(function (c) { return lerp(track.x[c], loc); })));
    return out;
  }
  function firstIndexAfter(ts, t) { var loc = locate(ts, t); return loc.i; }

  // ---- quadcopter: 3-D, orthographic, rotate by dragging ---------------------------
  var view = {az: (P.az || -55) * Math.PI / 180, el: (P.el || 22) * Math.PI / 180, size: 1};
  function rot(phi, theta, psi) {  // R = Rz(psi) Ry(theta) Rx(phi)
    var cf = Math.cos(phi), sf = Math.sin(phi), ct = Math.cos(theta), st = Math.sin(theta),
        cp = Math.cos(psi), sp = Math.sin(psi);
    return [[cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf]];
  }
  function mv(R, v) { return [0, 1, 2].map(function (i) { return R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2]; }); }
  function drawQuadcopter(t) {
    var L = P.lim, ca = Math.cos(view.az), sa = Math.sin(view.az), ce = Math.cos(view.el), se = Math.sin(view.el);
    var cx = (L.x[0] + L.x[1]) / 2, cy = (L.y[0] + L.y[1]) / 2, cz = (L.z[0] + L.z[1]) / 2;
    function uv(p) {
      var x = p[0] - cx, y = p[1] - cy, z = p[2] - cz;
      return [-sa * x + ca * y, -se * (ca * x + sa * y) + ce * z];
    }
    var corners = [], a, b, c;
    for (a = 0; a < 2; a++) for (b = 0; b < 2; b++) for (c = 0; c < 2; c++) corners.push([L.x[a], L.y[b], L.z[c]]);
    var us = corners.map(uv), umin = Math.min.apply(null, us.map(function (q) { return q[0]; })),
        umax = Math.max.apply(null, us.map(function (q) { return q[0]; })),
        vmin = Math.min.apply(null, us.map(function (q) { return q[1]; })),
        vmax = Math.max.apply(null, us.map(function (q) { return q[1]; }));
    var top = 56, margin = 30, s = Math.min((W - 2 * margin) / (umax - umin), (H - top - margin) / (vmax - vmin));
    var ox = W / 2 - s * (umin + umax) / 2, oy = top + (H - top - margin) / 2 + s * (vmin + vmax) / 2;
    function pr(p) { var q = uv(p); return [ox + s * q[0], oy - s * q[1]]; }
    // floor grid and box
    var g = mk('g', {stroke: '#e4e4e4', 'stroke-width': 1});
    var zf = L.z[0], k;
    for (k = Math.ceil(L.x[0]); k <= L.x[1]; k++) mk('polyline', {points: pts([pr([k, L.y[0], zf]), pr([k, L.y[1], zf])]), fill: 'none'}, g);
    for (k = Math.ceil(L.y[0]); k <= L.y[1]; k++) mk('polyline', {points: pts([pr([L.x[0], k, zf]), pr([L.x[1], k, zf])]), fill: 'none'}, g);
    var edges = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];
    var gb = mk('g', {stroke: '#b8b8b8', 'stroke-width': 1});
    edges.forEach(function (e) { mk('polyline', {points: pts([pr(corners[e[0]]), pr(corners[e[1]])]), fill: 'none'}, gb); });
    var gt = mk('g', {'font-size': 11, fill: '#777', 'text-anchor': 'middle'});
    for (k = Math.ceil(L.x[0]); k <= L.x[1]; k++) { var q = pr([k, L.y[0], zf]); mk('text', {x: n1(q[0]), y: n1(q[1] + 14)}, gt, String(k)); }
    for (k = Math.ceil(L.y[0]); k <= L.y[1]; k++) { var q2 = pr([L.x[1], k, zf]); mk('text', {x: n1(q2[0] + 12), y: n1(q2[1] + 10)}, gt, String(k)); }
    for (k = Math.ceil(L.z[0]); k <= L.z[1]; k++) { var q3 = pr([L.x[0], L.y[1], k]); mk('text', {x: n1(q3[0] - 14), y: n1(q3[1] + 4)}, gt, String(k)); }
    var lx = pr([(L.x[0] + L.x[1]) / 2, L.y[0], zf]), ly = pr([L.x[1], (L.y[0] + L.y[1]) / 2, zf]), lz = pr([L.x[0], L.y[1], L.z[1]]);
    mk('text', {x: n1(lx[0]), y: n1(lx[1] + 30), 'font-size': 13, fill: '#444'}, gt, 'x [m]');
    mk('text', {x: n1(ly[0] + 34), y: n1(ly[1] + 24), 'font-size': 13, fill: '#444'}, gt, 'y [m]');
    mk('text', {x: n1(lz[0] - 30), y: n1(lz[1]), 'font-size': 13, fill: '#444'}, gt, 'z [m]');
    var hud = [];
    D.tracks.forEach(function (tr, ti) {
      if (tr.r) {
        var tp = tr.t.map(function (_, i) { return pr([tr.r.x[i], tr.r.y[i], tr.r.z[i]]); });
        mk('polyline', {points: pts(tp), fill: 'none', stroke: '#1f77b4', 'stroke-width': 1.6, 'stroke-opacity': 0.8});
      }
      var sm = sample(tr, t), x = sm.x;
      // flown path, its shadow on the floor and a plumb line
      var fl = trail(tr, ['x', 'y', 'z'], t, 0, function (p) { return p; });
      mk('polyline', {points: pts(fl.map(function (p) { return pr([p[0], p[1], zf]); })), fill: 'none', stroke: '#ddd', 'stroke-width': 1.5});
      mk('polyline', {points: pts(fl.map(pr)), fill: 'none', stroke: '#555', 'stroke-width': 1.3, 'stroke-dasharray': '4 2'});
      var ctr = [x.x, x.y, x.z], R = rot(x.phi, x.theta, x.psi), arm = P.arm * view.size;
      var body = [[arm, 0, 0], [-arm, 0, 0], [0, arm, 0], [0, -arm, 0]];
      mk('polyline', {points: pts([pr(ctr), pr([x.x, x.y, zf])]), stroke: '#aaa', 'stroke-dasharray': '2 3', fill: 'none'});
      body.forEach(function (bv) {
        var w = mv(R, bv), tip = [ctr[0] + w[0], ctr[1] + w[1], ctr[2] + w[2]];
        mk('polyline', {points: pts([pr([ctr[0], ctr[1], zf]), pr([tip[0], tip[1], zf])]), stroke: '#c8c8c8', 'stroke-width': 3, 'stroke-linecap': 'round', fill: 'none'});
      });
      if (sm.r) { var rp = pr([sm.r.x, sm.r.y, sm.r.z]); mk('circle', {cx: n1(rp[0]), cy: n1(rp[1]), r: 4, fill: '#1f77b4'}); }
      body.forEach(function (bv, j) {
        var w = mv(R, bv), tip = [ctr[0] + w[0], ctr[1] + w[1], ctr[2] + w[2]], a2 = pr(ctr), b2 = pr(tip);
        mk('polyline', {points: pts([a2, b2]), stroke: COLORS[j], 'stroke-width': 4, 'stroke-linecap': 'round', fill: 'none'});
        mk('circle', {cx: n1(b2[0]), cy: n1(b2[1]), r: 2.5, fill: COLORS[j]});
      });
      var err = sm.r ? Math.sqrt(Math.pow(x.x - sm.r.x, 2) + Math.pow(x.y - sm.r.y, 2) + Math.pow(x.z - sm.r.z, 2)) : null;
      hud.push((D.tracks.length > 1 ? tr.label + ': ' : '') + 'p = (' + fmt(x.x, 2) + ',' + fmt(x.y, 2) + ',' + fmt(x.z, 2) + ') m' +
               (err !== null ? '   |p - p_ref| = ' + err.toFixed(3) + ' m' : '') +
               '   (phi, theta, psi) = (' + fmt(x.phi, 2) + ',' + fmt(x.theta, 2) + ',' + fmt(x.psi, 2) + ') rad');
      var uu = Object.keys(sm.u).map(function (k2) { return k2 + ' ' + sm.u[k2].toFixed(2); }).join('  ');
      if (uu) hud.push('controls (rad^2/s^2): ' + uu);
    });
    var gh = mk('g', {'font-size': 12, fill: '#333', 'font-family': 'monospace'});
    hud.forEach(function (line, i) { mk('text', {x: 10, y: 16 + 15 * i}, gh, line); });
    var gl = mk('g', {'font-size': 11, fill: '#333'});
    var items = [['target path', '#1f77b4'], ['flown path', '#555']].concat(
      ['+x arm', '-x arm', '+y arm', '-y arm'].map(function (n, j) { return [n, COLORS[j]]; }));
    items.forEach(function (it, i) {
      var y = H - 12 - 15 * (items.length - 1 - i);
      mk('line', {x1: W - 120, y1: y - 4, x2: W - 100, y2: y - 4, stroke: it[1], 'stroke-width': 3});
      mk('text', {x: W - 94, y: y}, gl, it[0]);
    });
    mk('text', {x: 10, y: H - 10, 'font-size': 11, fill: '#888'}, null, 'drag to rotate the view');
  }

  // ---- 2-D plants: one panel per track --------------------------------------------
  function panel(ti, lim) {  // world -> screen for panel ti, equal scales
    var pw = W / D.tracks.length, top = 44, m = 14;
    var sx = (pw - 2 * m) / (lim.x[1] - lim.x[0]), sy = (H - top - m - 40) / (lim.y[1] - lim.y[0]), s = Math.min(sx, sy);
    var ox = ti * pw + pw / 2 - s * (lim.x[0] + lim.x[1]) / 2, oy = top + (H - top - m - 40) / 2 + s * (lim.y[0] + lim.y[1]) / 2;
    return {x0: ti * pw, w: pw, s: s, map: function (p) { return [ox + s * p[0], oy - s * p[1]]; }};
  }
  function panelFrame(pn, tr, lines) {
    mk('rect', {x: pn.x0 + 2, y: 2, width: pn.w - 4, height: H - 4, fill: 'none', stroke: '#ddd'});
    mk('text', {x: pn.x0 + 10, y: 18, 'font-size': 13, 'font-weight': 'bold', fill: '#333'}, null, tr.label);
    var g = mk('g', {'font-size': 12, fill: '#333', 'font-family': 'monospace'});
    lines.forEach(function (l, i) { mk('text', {x: pn.x0 + 10, y: H - 30 + 15 * i}, g, l); });
  }
  function links(pn, pivots, color, width, opacity, dash) {
    var sp = pivots.map(pn.map);
    var attrs = {points: pts(sp), fill: 'none', stroke: color, 'stroke-width': width, 'stroke-linecap': 'round',
                 'stroke-linejoin': 'round', 'stroke-opacity': opacity};
    if (dash) attrs['stroke-dasharray'] = dash;
    mk('polyline', attrs);
    return sp;
  }
  function acrobotPoints(q1, q2) {
    var p1 = [P.l1 * Math.sin(q1), -P.l1 * Math.cos(q1)];
    return [[0, 0], p1, [p1[0] + P.l2 * Math.sin(q1 + q2), p1[1] - P.l2 * Math.cos(q1 + q2)]];
  }
  function drawAcrobot(t) {
    var R = (P.l1 + P.l2) * 1.08, lim = {x: [-R, R], y: [-R, R]};
    D.tracks.forEach(function (tr, ti) {
      var pn = panel(ti, lim), sm = sample(tr, t), c = pn.map([0, 0]);
      mk('circle', {cx: n1(c[0]), cy: n1(c[1]), r: n1(pn.s * (P.l1 + P.l2)), fill: 'none', stroke: '#eee', 'stroke-dasharray': '4 4'});
      links(pn, [[-R, 0], [R, 0]], '#eee', 1, 1);
      links(pn, acrobotPoints(Math.PI, 0), '#2ca02c', 2, 0.35, '5 4');  // upright
      if (sm.r) links(pn, acrobotPoints(sm.r.q1, sm.r.q2), '#000', 5, 0.18);  // the plan
      var i0 = firstIndexAfter(tr.t, t - 1.0);
      mk('polyline', {points: pts(trail(tr, ['q1', 'q2'], t, i0, function (q) { return pn.map(acrobotPoints(q[0], q[1])[2]); })),
                      fill: 'none', stroke: '#e07b00', 'stroke-opacity': 0.45, 'stroke-width': 1.5});
      var p = acrobotPoints(sm.x.q1, sm.x.q2).map(pn.map);
      mk('polyline', {points: pts([p[0], p[1]]), stroke: '#1f4e79', 'stroke-width': 7, 'stroke-linecap': 'round', fill: 'none'});
      mk('polyline', {points: pts([p[1], p[2]]), stroke: '#e07b00', 'stroke-width': 7, 'stroke-linecap': 'round', fill: 'none'});
      mk('circle', {cx: n1(p[0][0]), cy: n1(p[0][1]), r: 6, fill: '#222'});
      mk('circle', {cx: n1(p[1][0]), cy: n1(p[1][1]), r: 5, fill: '#fff', stroke: '#222', 'stroke-width': 2});
      var tau = sm.u.tau !== undefined ? '   tau = ' + fmt(sm.u.tau, 2) + ' N m' : '';
      panelFrame(pn, tr, ['q1 = ' + fmt(sm.x.q1, 3) + ' rad  q2 = ' + fmt(sm.x.q2, 3) + ' rad',
                          (sm.r ? 'grey: plan' : '') + tau]);
    });
    legend2d([['link 1 (l1 = ' + P.l1 + ' m)', '#1f4e79'], ['link 2 (l2 = ' + P.l2 + ' m)', '#e07b00'], ['upright (q1 = pi)', '#2ca02c']]);
  }
  function drawPendulum(t) {
    var R = P.L * 1.15, lim = {x: [-R, R], y: [-R, R]};
    D.tracks.forEach(function (tr, ti) {
      var pn = panel(ti, lim), sm = sample(tr, t);
      function tip(th) { return [P.L * Math.sin(th), -P.L * Math.cos(th)]; }
      links(pn, [[-R, 0], [R, 0]], '#eee', 1, 1);
      if (sm.r) links(pn, [[0, 0], tip(sm.r.theta)], '#000', 5, 0.18);
      var p = [[0, 0], tip(sm.x.theta)].map(pn.map);
      mk('polyline', {points: pts(p), stroke: '#1f4e79', 'stroke-width': 5, 'stroke-linecap': 'round', fill: 'none'});
      mk('circle', {cx: n1(p[0][0]), cy: n1(p[0][1]), r: 5, fill: '#222'});
      mk('circle', {cx: n1(p[1][0]), cy: n1(p[1][1]), r: 12, fill: '#e07b00'});
      panelFrame(pn, tr, ['theta = ' + fmt(sm.x.theta, 3) + ' rad  omega = ' + fmt(sm.x.omega, 3) + ' rad/s',
                          (sm.u.tau !== undefined ? 'tau = ' + fmt(sm.u.tau, 2) + ' N m' : '') + (sm.r ? '   grey: reference' : '')]);
    });
    legend2d([['rod (L = ' + P.L + ' m)', '#1f4e79']]);
  }
  function drawPlanarQuadrotor(t) {
    var lim = P.lim;
    D.tracks.forEach(function (tr, ti) {
      var pn = panel(ti, lim), sm = sample(tr, t), x = sm.x, k;
      var g = mk('g', {stroke: '#eee', 'stroke-width': 1});
      for (k = Math.ceil(lim.x[0]); k <= lim.x[1]; k++) mk('polyline', {points: pts([pn.map([k, lim.y[0]]), pn.map([k, lim.y[1]])]), fill: 'none'}, g);
      for (k = Math.ceil(lim.y[0]); k <= lim.y[1]; k++) mk('polyline', {points: pts([pn.map([lim.x[0], k]), pn.map([lim.x[1], k])]), fill: 'none'}, g);
      var gt = mk('g', {'font-size': 10, fill: '#999'});
      for (k = Math.ceil(lim.x[0]); k <= lim.x[1]; k++) { var q = pn.map([k, lim.y[0]]); mk('text', {x: n1(q[0] + 2), y: n1(q[1] - 3)}, gt, k + ' m'); }
      for (k = Math.ceil(lim.y[0]); k <= lim.y[1]; k++) { var q2 = pn.map([lim.x[0], k]); mk('text', {x: n1(q2[0] + 2), y: n1(q2[1] - 3)}, gt, k + ' m'); }
      if (tr.r) mk('polyline', {points: pts(tr.t.map(function (_, i) { return pn.map([tr.r.x[i], tr.r.y[i]]); })), fill: 'none', stroke: '#1f77b4', 'stroke-dasharray': '5 3'});
      if (sm.r) { var rp = pn.map([sm.r.x, sm.r.y]); mk('path', {d: 'M' + n1(rp[0] - 7) + ',' + n1(rp[1]) + 'h14M' + n1(rp[0]) + ',' + n1(rp[1] - 7) + 'v14', stroke: '#1f77b4', 'stroke-width': 2}); }
      mk('polyline', {points: pts(trail(tr, ['x', 'y'], t, 0, pn.map)), fill: 'none', stroke: '#777', 'stroke-width': 1.3});
      var e = [Math.cos(x.theta), Math.sin(x.theta)], nrm = [-Math.sin(x.theta), Math.cos(x.theta)];
      var r1 = [x.x + P.r * e[0], x.y + P.r * e[1]], r2 = [x.x - P.r * e[0], x.y - P.r * e[1]];
      var hover = P.m * P.g / 2, ul = [sm.u.u1, sm.u.u2];
      [r1, r2].forEach(function (rp2, j) {
        if (ul[j] === undefined) return;
        var len = 0.35 * ul[j] / hover, a2 = pn.map(rp2), b2 = pn.map([rp2[0] + len * nrm[0], rp2[1] + len * nrm[1]]);
        mk('polyline', {points: pts([a2, b2]), stroke: ul[j] >= 0 ? '#d62728' : '#9467bd', 'stroke-width': 2.5, fill: 'none'});
        mk('circle', {cx: n1(b2[0]), cy: n1(b2[1]), r: 3, fill: ul[j] >= 0 ? '#d62728' : '#9467bd'});
      });
      var a = pn.map(r1), b = pn.map(r2), c = pn.map([x.x, x.y]);
      mk('polyline', {points: pts([a, b]), stroke: '#1f4e79', 'stroke-width': 6, 'stroke-linecap': 'round', fill: 'none'});
      mk('circle', {cx: n1(c[0]), cy: n1(c[1]), r: 5, fill: '#1f4e79'});
      [a, b].forEach(function (q3, j) { mk('text', {x: n1(q3[0] - 6), y: n1(q3[1] + 18), 'font-size': 11, fill: '#1f4e79'}, null, 'u' + (j + 1)); });
      panelFrame(pn, tr, ['x = ' + fmt(x.x, 3) + ' m  y = ' + fmt(x.y, 3) + ' m  theta = ' + fmt(x.theta, 3) + ' rad',
                          (sm.u.u1 !== undefined ? 'u1 = ' + fmt(sm.u.u1, 2) + ' N  u2 = ' + fmt(sm.u.u2, 2) + ' N' : '')]);
    });
    legend2d([['body (2r = ' + (2 * P.r) + ' m)', '#1f4e79'], ['thrust (hover = ' + (P.m * P.g / 2).toFixed(3) + ' N)', '#d62728'],
              ['target', '#1f77b4'], ['flown path', '#777']]);
  }
  function legend2d(items) {
    var g = mk('g', {'font-size': 11, fill: '#333'});
    items.forEach(function (it, i) {
      var y = 34 + 14 * i, x = W - 170;
      mk('line', {x1: x, y1: y - 4, x2: x + 18, y2: y - 4, stroke: it[1], 'stroke-width': 3}, g);
      mk('text', {x: x + 24, y: y}, g, it[0]);
    });
  }

  var DRAW = {quadcopter: drawQuadcopter, acrobot: drawAcrobot, pendulum: drawPendulum, planar_quadrotor: drawPlanarQuadrotor}[P.kind];

  // ---- player ----------------------------------------------------------------------
  var t0 = D.t0, t1 = D.t1, cur = t0, playing = true, last = null, hold = 0;
  var play = document.getElementById('play'), slider = document.getElementById('slider'),
      clock = document.getElementById('clock'), speedSel = document.getElementById('speed'),
      loop = document.getElementById('loop'), bigger = document.getElementById('bigger');
  D.speeds.forEach(function (s) {
    var o = document.createElement('option'); o.value = String(s); o.textContent = s + '\u00d7';
    if (s === D.speed) o.selected = true;
    speedSel.appendChild(o);
  });
  function render(t) {
    cur = Math.min(Math.max(t, t0), t1);
    clear(svg);
    DRAW(cur);
    var after = (D.tf !== undefined && D.tf !== null && cur > D.tf) ? '  (after t_f = ' + D.tf + ' s)' : '';
    clock.textContent = 't = ' + cur.toFixed(2) + ' s / ' + t1.toFixed(2) + ' s' + after;
    slider.value = String(Math.round(1000 * (cur - t0) / Math.max(t1 - t0, 1e-9)));
    return svg;
  }
  function tick(ts) {
    if (!playing) { last = null; return; }
    if (last !== null) {
      var dt = (ts - last) / 1000 * parseFloat(speedSel.value);
      if (cur >= t1) {
        hold += (ts - last) / 1000;
        if (hold > 1.0) { hold = 0; if (loop.checked) cur = t0; else { playing = false; play.textContent = 'Play'; } }
      } else cur += dt;
    }
    last = ts;
    render(cur);
    if (playing) window.requestAnimationFrame(tick);
  }
  play.addEventListener('click', function () {
    playing = !playing; play.textContent = playing ? 'Pause' : 'Play';
    if (playing) { if (cur >= t1) cur = t0; last = null; window.requestAnimationFrame(tick); }
  });
  slider.addEventListener('input', function () {
    render(t0 + (t1 - t0) * parseFloat(slider.value) / 1000);
  });
  document.addEventListener('keydown', function (ev) { if (ev.key === ' ') { ev.preventDefault(); play.click(); } });
  if (bigger) bigger.addEventListener('change', function () { view.size = bigger.checked ? 3 : 1; render(cur); });
  if (P.kind === 'quadcopter') {
    var drag = null;
    svg.addEventListener('pointerdown', function (ev) { drag = [ev.clientX, ev.clientY, view.az, view.el]; });
    window.addEventListener('pointerup', function () { drag = null; });
    svg.addEventListener('pointermove', function (ev) {
      if (!drag) return;
      view.az = drag[2] - (ev.clientX - drag[0]) * 0.01;
      view.el = Math.max(-1.5, Math.min(1.5, drag[3] + (ev.clientY - drag[1]) * 0.01));
      if (!playing) render(cur);
    });
  }
  window.nmpcAnimation = {render: render, t0: t0, t1: t1};
  render(t0);
  window.requestAnimationFrame(tick);
})();
"""

_NOTES = {
    "quadcopter": "Arms: four segments of 0.2 m from the centre along body &plusmn;x (red, green) and &plusmn;y "
                  "(blue, magenta), rotated by R = Rz(&psi;) Ry(&theta;) Rx(&phi;); blue: the target path and the "
                  "current reference point; dashed: the flown path, grey: its shadow on the floor. Orthographic "
                  "view; drag to rotate. Space: play/pause.",
    "acrobot": "Link 1 tip at (l1 sin q1, &minus;l1 cos q1), link 2 tip at + (l2 sin(q1+q2), &minus;l2 cos(q1+q2)); "
               "q1 = 0 hangs straight down. Faint black: the plan (reference) at the same time; dashed green: "
               "upright; orange trail: the last second of the tip. l2 = 2 lc2 (the dynamics do not use l2).",
    "pendulum": "Rod tip at (L sin &theta;, &minus;L cos &theta;), &theta; = 0 hanging; faint: the reference.",
    "planar_quadrotor": "Body bar of length 2r rotated by &theta;; arrows: rotor thrusts u1 (body +x end) and u2 "
                        "along the body normal, scaled so that a hovering rotor (mg/2) is 0.35 m; purple when "
                        "negative. Cross: the target.",
}


def write_animation(res):
    data = animation_data(res)
    if data is None:
        return None
    kind = data["plant"]["kind"]
    if kind == "quadcopter":
        data["width"], data["height"] = 900, 640
        extra = '<label><input id="bigger" type="checkbox"> drone drawn 3&times; larger</label>'
    else:
        data["width"], data["height"] = max(460 * len(data["tracks"]), 620), 500
        extra = ""
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    doc = _HTML % {"title": html.escape(data["title"]), "subtitle": html.escape(data["subtitle"]),
                   "width": data["width"], "height": data["height"], "extra_controls": extra,
                   "note": _NOTES.get(kind, ""), "data": payload, "script": _SCRIPT.strip()}
    path = os.path.join(res.dir, "animation.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(doc)
    os.replace(tmp, path)
    return path


# --------------------------------------------------------------------------

def plot_dir(d):
    res = Results(d)
    written = []
    if "sweep" in res.kinds:
        written.append(plot_sweep(res))
        written.append(plot_montecarlo(res))
    if "run" in res.kinds:
        for f in (plot_run_states, plot_run_controls, plot_run_path, plot_run_solves,
                  plot_run_plans):
            written.append(f(res))
    if "trajopt" in res.kinds:
        for f in (plot_trajopt_states, plot_trajopt_controls, plot_trajopt_path):
            written.append(f(res))
    written.append(write_animation(res))
    return res, [w for w in written if w]


def main(argv):
    args = argv[1:]
    if not args or any(a in ("-h", "--help") for a in args):
        (sys.stdout if args else sys.stderr).write(__doc__)
        return 0 if args else 2
    _import_plotting()
    failures = 0
    for d in args:
        try:
            res, written = plot_dir(d)
        except ResultsError as e:
            sys.stderr.write("plot.py: error: %s\n" % e)
            failures += 1
            continue
        print("%s (%s, %s): %s" % (d, "+".join(res.kinds), res.plant or "-",
                                    ", ".join(os.path.basename(w) for w in written)))
    return 2 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
