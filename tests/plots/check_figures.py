#!/usr/bin/env python3
"""Plots results directories with scripts/plot.py and checks each figure
before it is saved:

    python3 tests/plots/check_figures.py REPORT.json DIR [DIR...]

For every figure: no legend overlaps the data area of any axes (legends sit
outside the axes); in every axes holding bars, each bar colour is the colour
of an entry in that axes' legend (a failed solve's red bar has a red legend
entry). REPORT.json receives, per written file (DIR/NAME.png), the panels'
y labels, y scales, line labels and legend texts, for the caller's checks.
Exit status 0 when every figure passes, 1 otherwise (each problem printed).
"""

import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
import plot  # noqa: E402

plot._import_plotting()
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

problems = []
report = {}


def _legends(fig):
    out = list(fig.legends)
    for ax in fig.axes:
        out.extend(c for c in ax.get_children() if c.__class__.__name__ == "Legend")
    return out


def _handles(legend):
    return getattr(legend, "legend_handles", None) or getattr(legend, "legendHandles", [])


def _color(artist):
    for get in ("get_facecolor", "get_color", "get_markerfacecolor"):
        if hasattr(artist, get):
            c = getattr(artist, get)()
            try:
                if hasattr(c, "ndim") and c.ndim == 2:
                    c = c[0]
                return tuple(round(v, 3) for v in to_rgba(c))
            except (ValueError, TypeError):
                continue
    return None


def inspect(fig, path):
    name = os.path.join(os.path.basename(os.path.dirname(path)), os.path.basename(path))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"
            and ax.name != "3d"]
    for lg in _legends(fig):
        box = lg.get_window_extent(renderer)
        for ax in axes:
            inter = Bbox.intersection(ax.get_window_extent(renderer), box)
            if inter is not None and inter.width > 1 and inter.height > 1:
                problems.append("%s: legend (%s ...) overlaps the data area of panel '%s'"
                                % (name, lg.get_texts()[0].get_text() if lg.get_texts() else "",
                                   ax.get_ylabel()))
    for ax in axes:
        bars = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_height() != 0]
        if not bars:
            continue
        lg = ax.get_legend()
        keys = {_color(h) for h in _handles(lg)} if lg else set()
        for c in sorted({_color(p) for p in bars}):
            if c not in keys:
                problems.append("%s: panel '%s' has bars of colour %s that no legend entry shows"
                                % (name, ax.get_ylabel(), c))
    report[name] = {
        "panels": [{"ylabel": ax.get_ylabel(), "yscale": ax.get_yscale(),
                    "lines": [l.get_label() for l in ax.get_lines()],
                    "legend": [t.get_text() for t in ax.get_legend().get_texts()]
                    if ax.get_legend() else []} for ax in axes],
        "figure_legends": [t.get_text() for lg in fig.legends for t in lg.get_texts()],
    }


_save = plot._save


def _checked_save(fig, path):
    inspect(fig, path)
    return _save(fig, path)


plot._save = _checked_save


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    for d in argv[2:]:
        try:
            plot.plot_dir(d)
        except plot.ResultsError as e:
            problems.append("%s: %s" % (d, e))
    with open(argv[1], "w") as f:
        json.dump(report, f, indent=1)
    for p in problems:
        print("check_figures: FAIL: %s" % p, file=sys.stderr)
    print("check_figures: %d figures in %d directories, %d problems"
          % (len(report), len(argv) - 2, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
