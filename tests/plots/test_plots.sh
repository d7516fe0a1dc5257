#!/usr/bin/env bash
# Plots and animations for every shipped scenario (issue 6 acceptance):
#
#   bash tests/plots/test_plots.sh [NMPC_SIM_BINARY]
#
# Runs scripts/plot_all.sh into a temporary directory, then checks for every
# scenario that each expected PNG exists, is a PNG (signature, IHDR first,
# IEND last), is at least 400x300 pixels and larger than 10 kB, and that
# animation.html exists, parses as HTML, holds an inline <svg> and a script
# with valid JSON data, references nothing external (no http:// or https://,
# no src= or href=, no <link>) and is of sensible size (5 kB .. 5 MB). When
# node is installed, the animation script is also run against a minimal fake
# DOM (tests/plots/render_frame.js) at the start, middle and end.
# KEEP_PLOTS=DIR keeps the results in DIR instead of a temporary directory.
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export NMPC_SIM="${1:-${NMPC_SIM:-$root/build/apps/nmpc-sim/nmpc-sim}}"
python="${PYTHON:-python3}"
# plot.py falls back to Debian's python3 by itself; the checks below use only
# the standard library.

if [ -n "${KEEP_PLOTS:-}" ]; then
  out="$KEEP_PLOTS"
  mkdir -p "$out"
else
  out="$(mktemp -d "${TMPDIR:-/tmp}/nmpc-plots.XXXXXX")"
  trap 'rm -rf "$out"' EXIT
fi

echo "test_plots: binary $NMPC_SIM, output $out"
if ! bash "$root/scripts/plot_all.sh" "$out"; then
  echo "test_plots: FAIL: scripts/plot_all.sh failed" >&2
  exit 1
fi

"$python" - "$root" "$out" <<'PY' || exit 1
import html.parser, json, os, re, struct, sys

root, out = sys.argv[1], sys.argv[2]
errors = []
checked = {"png": 0, "html": 0}


def top_level(text, section):
    """Lines of a top-level YAML section (indented lines after `section:`)."""
    m = re.search(r"^%s:[^\n]*\n((?:[ \t]+[^\n]*\n|\s*\n)*)" % section, text, re.M)
    return m.group(1) if m else ""


def sub_type(text, section):
    m = re.search(r"^  type:\s*([A-Za-z_]+)", top_level(text, section), re.M)
    return m.group(1) if m else None


def check_png(path):
    if not os.path.isfile(path):
        return "missing"
    size = os.path.getsize(path)
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "not a PNG (signature %r)" % data[:8]
    if data[12:16] != b"IHDR":
        return "first chunk is %r, not IHDR" % data[12:16]
    w, h = struct.unpack(">II", data[16:24])
    if w < 400 or h < 300:
        return "%dx%d pixels, expected at least 400x300" % (w, h)
    if data[-8:-4] != b"IEND":
        return "does not end with IEND (truncated?)"
    if size <= 10 * 1024:
        return "%d bytes, expected more than 10 kB" % size
    return None


class Parser(html.parser.HTMLParser):
    VOID = {"meta", "input", "br", "img", "hr", "link", "area", "base", "col", "embed",
            "source", "track", "wbr", "param"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.tags, self.problems, self.scripts, self.cur = [], set(), [], [], None

    def handle_starttag(self, tag, attrs):
        self.tags.add(tag)
        for k, v in attrs:
            if k in ("src", "href"):
                self.problems.append("<%s %s=%r>" % (tag, k, v))
        if tag == "script":
            self.cur = (dict(attrs), [])
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.tags.add(tag)

    def handle_endtag(self, tag):
        if tag in self.VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.problems.append("unbalanced </%s> (open: %s)" % (tag, "/".join(self.stack[-3:])))
            if tag in self.stack:
                while self.stack.pop() != tag:
                    pass
            return
        self.stack.pop()
        if tag == "script" and self.cur is not None:
            self.scripts.append((self.cur[0], "".join(self.cur[1])))
            self.cur = None

    def handle_data(self, data):
        if self.cur is not None:
            self.cur[1].append(data)


def check_html(path):
    if not os.path.isfile(path):
        return "missing"
    size = os.path.getsize(path)
    if not 5 * 1024 <= size <= 5 * 1024 * 1024:
        return "%d bytes, expected 5 kB .. 5 MB" % size
    text = open(path, encoding="utf-8").read()
    if not text.lstrip().lower().startswith("<!doctype html>"):
        return "no <!DOCTYPE html>"
    low = text.lower()
    for bad in ("http://", "https://", "<link", "@import", "url("):
        if bad in low:
            return "references external resources (%s)" % bad
    p = Parser()
    p.feed(text)
    p.close()
    if p.problems:
        return "; ".join(p.problems[:3])
    if p.stack:
        return "unclosed elements: %s" % "/".join(p.stack)
    for tag in ("html", "head", "body", "svg", "script"):
        if tag not in p.tags:
            return "no <%s>" % tag
    data = [s for a, s in p.scripts if a.get("type") == "application/json"]
    code = [s for a, s in p.scripts if "type" not in a]
    if not data or not code:
        return "expected a JSON data script and a code script"
    try:
        d = json.loads(data[0])
    except ValueError as e:
        return "data is not JSON: %s" % e
    if not d.get("tracks") or not all(t.get("t") for t in d["tracks"]):
        return "data has no tracks"
    if len(code[0]) < 2000:
        return "script suspiciously short"
    return None


scenarios = sorted(f[:-5] for f in os.listdir(os.path.join(root, "scenarios")) if f.endswith(".yaml"))
if not scenarios:
    errors.append("no scenarios found")
for stem in scenarios:
    text = open(os.path.join(root, "scenarios", stem + ".yaml")).read()
    d = os.path.join(out, stem)
    plant = sub_type(text, "plant")
    if re.search(r"^trajopt:", text, re.M):
        pngs = ["trajopt_states.png", "trajopt_controls.png"]
        if plant == "planar_quadrotor":
            pngs.append("trajopt_path.png")
    else:
        pngs = ["states.png", "controls.png"]
        if plant in ("quadcopter", "planar_quadrotor"):
            pngs.append("path.png")
        if sub_type(text, "controller") == "nmpc":
            pngs.append("solves.png")
    for f in pngs:
        e = check_png(os.path.join(d, f))
        checked["png"] += 1
        if e:
            errors.append("%s/%s: %s" % (stem, f, e))
    if plant in ("quadcopter", "acrobot", "pendulum", "planar_quadrotor"):
        e = check_html(os.path.join(d, "animation.html"))
        checked["html"] += 1
        if e:
            errors.append("%s/animation.html: %s" % (stem, e))
    print("test_plots: %-40s %s%s" % (stem, ", ".join(pngs),
                                      ", animation.html" if plant else ""))

if errors:
    print("test_plots: FAIL:\n  " + "\n  ".join(errors), file=sys.stderr)
    sys.exit(1)
print("test_plots: %d scenarios, %d PNG and %d HTML files valid"
      % (len(scenarios), checked["png"], checked["html"]))
PY

if command -v node >/dev/null 2>&1; then
  fails=0
  for f in "$out"/*/animation.html; do
    for frac in 0 0.5 1; do
      if ! node "$here/render_frame.js" "$f" "$frac" /dev/null 2>"$out/render.err"; then
        echo "test_plots: FAIL: $f at $frac: $(cat "$out/render.err")" >&2
        fails=$((fails + 1))
      fi
    done
  done
  [ "$fails" -eq 0 ] || exit 1
  echo "test_plots: every animation script draws its first, middle and last frame (node)"
else
  echo "test_plots: node not installed: the animation scripts were checked structurally only"
fi
# Results plot.py has never seen (a made-up plant, old and bare formats, a
# sweep): plotted from the column names alone, each figure checked for
# legends over data and bar colours without a legend entry.
"$python" "$here/fake_results.py" "$out/fake" || exit 1
"$python" "$here/check_figures.py" "$out/fake/report.json" "$out/fake/generic" \
  "$out/fake/generic_bare" "$out/fake/generic_old" "$out/fake/sweep_fake" || exit 1
"$python" - "$out/fake/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
need = ["generic/states.png", "generic/controls.png", "generic/solves.png", "generic/plans.png",
        "generic_bare/states.png", "generic_old/states.png", "sweep_fake/sweep.png"]
errors = ["%s: not written" % n for n in need if n not in r]
if "generic/solves.png" in r:
    if r["generic/solves.png"]["panels"][0]["yscale"] != "log":
        errors.append("solve times spanning three decades are not on a log axis")
if "generic/controls.png" in r:
    if not any("reference" in l for l in r["generic/controls.png"]["panels"][0]["lines"]):
        errors.append("the ref_<control> feed-forward is not drawn")
if "sweep_fake/sweep.png" in r:
    labels = [p["ylabel"] for p in r["sweep_fake/sweep.png"]["panels"]]
    if "RMSE of c_a [mol/l]" not in labels or any(l == "tracking RMSE" for l in labels):
        errors.append("sweep.png: RMSE panels %s are not one per state with its unit" % labels)
if errors:
    print("test_plots: FAIL:\n  " + "\n  ".join(errors), file=sys.stderr)
    sys.exit(1)
PY
# A small Monte Carlo sweep (the shipped study's scenario, 4 samples, 1 s):
# montecarlo.png with an envelope panel per position and the histograms.
if ! "$NMPC_SIM" sweep "$root/scenarios/quad_montecarlo.yaml" --set simulation.t_end=1 \
    --samples 4 --seed 1 --vary 'plant.params.m=normal(2,0.1)' \
    --vary 'plant.x0[0]=uniform(1.5,2.5)' -j 2 -q -o "$out/montecarlo" --force; then
  echo "test_plots: FAIL: the Monte Carlo sweep failed" >&2
  exit 1
fi
"$python" "$here/check_figures.py" "$out/mc_report.json" "$out/montecarlo" || exit 1
"$python" - "$out/mc_report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
errors = []
if "montecarlo/montecarlo.png" not in r:
    errors.append("montecarlo.png: not written")
else:
    panels = r["montecarlo/montecarlo.png"]["panels"]
    env = [p for p in panels if p["ylabel"] != "points"]
    if [p["ylabel"] for p in env] != ["$\\mathrm{x}$ [m]", "$\\mathrm{y}$ [m]", "$\\mathrm{z}$ [m]"]:
        errors.append("montecarlo.png: envelope panels %s are not x, y, z in m" % [p["ylabel"] for p in env])
    for p in env:
        if p["legend"][:4] != ["min-max (4 points)", "p5-p95", "median", "reference"]:
            errors.append("montecarlo.png: panel %s legend %s" % (p["ylabel"], p["legend"]))
    hists = [p for p in panels if p["ylabel"] == "points"]
    if len(hists) != 3 or any(p["legend"][0] != "4 points" for p in hists):
        errors.append("montecarlo.png: histograms %s" % [p["legend"] for p in hists])
if errors:
    print("test_plots: FAIL:\n  " + "\n  ".join(errors), file=sys.stderr)
    sys.exit(1)
PY
echo "test_plots: Monte Carlo sweep: montecarlo.png valid"
if "$python" "$root/scripts/plot.py" "$out/fake/not_results" 2>/dev/null; then
  echo "test_plots: FAIL: a directory that is not results was plotted" >&2
  exit 1
fi
echo "test_plots: made-up plant, bare and old formats, sweep: figures valid"
echo "test_plots: PASS"
