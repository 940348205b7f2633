#!/usr/bin/env python3
"""The main job's summary page: what a genome evolved in the error-free iAnt grid collects in
the iAnt world and on the clean reference robot, and how the iAnt world's emergent errors
compare with what the lab measured on its robots (docs/iant-robot.md).

    scripts/story.py COMPARE_DIR GRID_DIR OUT.md [--video FILE] [--evolve DIR]

COMPARE_DIR is a `formica compare` output with the world `iant` (worlds/iant.yaml), the one
held to the lab's figures, and the reference robot first; GRID_DIR a `formica evaluate`
output of the grid (its lattice differs from the physics worlds', so the grid is set beside
them by Welch's t, not paired). Writes OUT.md atomically; exit 2 on folders that are not
such outputs."""
import csv
import importlib.util
import json
import math
import os
import sys
import tempfile

# The lab's measured error (docs/iant-robot.md): sd per axis in cm of the distance d in cm.
LOCALISATION = ((0.164, -15.3), (0.166, -16.1))
TRAVEL = ((0.045, 9.32), (0.173, -13.9))
TAG_DETECTION, NEIGHBOUR_DETECTION = 0.55, 0.43
# The tolerances issue 15 set for the iAnt world (docs/iant-world.md): +-0.08 on a
# probability, +-35% on an error's sd.
PROBABILITY_TOLERANCE, SD_TOLERANCE = 0.08, 0.35
BINS = (2, 3, 4)  # the 2-3, 3-4 and 4-5 m bins
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(message):
    print(f"scripts/story.py: {message}", file=sys.stderr)
    sys.exit(2)


def lab_sd_cm(line, d_m):
    slope, intercept = line
    return max(slope * d_m * 100 + intercept, 0.0)


def read_compare(folder):
    try:
        with open(os.path.join(folder, "summary.csv"), newline="") as f:
            summary = list(csv.DictReader(f))
        with open(os.path.join(folder, "paired.csv"), newline="") as f:
            paired = list(csv.DictReader(f))
        with open(os.path.join(folder, "emergent.json")) as f:
            emergent = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{folder}: not a formica compare output ({e})")
    if not summary or "world" not in summary[0] or "mean" not in summary[0]:
        fail(f"{folder}/summary.csv: no worlds in it")
    return summary, paired, emergent


def bin_of(bins, lo):
    for b in bins:
        if abs(b["from_m"] - lo) < 1e-9:
            return b
    return None


def figures(e):
    """The eleven figures: (label, formica's, the lab's, tolerance text, within)."""
    out = []
    for key, lab in (("tag_detection_probability", TAG_DETECTION), ("neighbour_detection_probability", NEIGHBOUR_DETECTION)):
        v = e.get(key)
        name = key.replace("_", " ")
        if v is None:
            out.append((name, "–", f"{lab:.2f}", f"± {PROBABILITY_TOLERANCE:.2f}", None))
        else:
            out.append((name, f"{v:.3f}", f"{lab:.2f}", f"± {PROBABILITY_TOLERANCE:.2f}", abs(v - lab) <= PROBABILITY_TOLERANCE))
    for lo in BINS:
        b = bin_of(e.get("localisation_error", []), lo)
        mid = lo + 0.5
        for axis, key in ((0, "sd_x_m"), (1, "sd_y_m")):
            lab = lab_sd_cm(LOCALISATION[axis], mid)
            label = f"localisation sd {'xy'[axis]}, {lo}–{lo + 1} m"
            if b is None or b.get(key) is None:
                out.append((label, "–", f"{lab:.1f} cm", "± 35%", None))
                continue
            v = b[key] * 100
            out.append((f"{label} (n {int(b['n'])})", f"{v:.1f} cm", f"{lab:.1f} cm", "± 35%", abs(v / lab - 1) <= SD_TOLERANCE))
    for lo in BINS:
        b = bin_of(e.get("travel_error", []), lo)
        mid = lo + 0.5
        lab = math.sqrt((lab_sd_cm(TRAVEL[0], mid) ** 2 + lab_sd_cm(TRAVEL[1], mid) ** 2) / 2)
        label = f"travel rms of the axes' sd, {lo}–{lo + 1} m"
        if b is None or b.get("sd_x_m") is None or b.get("sd_y_m") is None:
            out.append((label, "–", f"{lab:.1f} cm", "± 35%", None))
            continue
        v = math.sqrt((b["sd_x_m"] ** 2 + b["sd_y_m"] ** 2) / 2) * 100
        out.append((f"{label} (n {int(b['n'])})", f"{v:.1f} cm", f"{lab:.1f} cm", "± 35%", abs(v / lab - 1) <= SD_TOLERANCE))
    return out


def per_axis(e):
    """Each axis of the lab's two profiles at 1-2 to 5-6 m against the lab's x and y lines:
    (error, bin, axis, formica's cm or None, the lab's cm, events, whether the check scores it).
    The check (figures) scores localisation per axis at 2-5 m and travel only as the rms of
    its axes, so travel per axis and the 1-2 and 5-6 m bins are out of its sample."""
    out = []
    for name, key, lines in (("localisation", "localisation_error", LOCALISATION), ("travel", "travel_error", TRAVEL)):
        for lo in (1, 2, 3, 4, 5):
            b = bin_of(e.get(key, []), lo)
            for axis in (0, 1):
                v = None if b is None or b.get(f"sd_{'xy'[axis]}_m") is None else 100 * b[f"sd_{'xy'[axis]}_m"]
                scored = name == "localisation" and lo in BINS
                out.append((name, lo, "xy"[axis], v, lab_sd_cm(lines[axis], lo + 0.5), 0 if b is None else int(b["n"]), scored))
    return out


def load_swap_report():
    spec = importlib.util.spec_from_file_location("iant_swap_report", os.path.join(REPO, "scripts", "iant_swap_report.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def grid_collected(folder):
    try:
        with open(os.path.join(folder, "evaluations.csv"), newline="") as f:
            rows = [r for r in csv.DictReader(f) if r.get("ok", "1") in ("1", "true")]
        values = [float(r["collected"]) for r in rows]
    except (OSError, ValueError, KeyError) as e:
        fail(f"{folder}: not a formica evaluate output ({e})")
    if len(values) < 2:
        fail(f"{folder}/evaluations.csv: fewer than 2 completed evaluations")
    return values


def welch(x, y, stats):
    """x's mean less y's, its 95% half-width, t and p by Welch's t."""
    nx, ny = len(x), len(y)
    mx, my = sum(x) / nx, sum(y) / ny
    vx = sum((v - mx) ** 2 for v in x) / (nx - 1)
    vy = sum((v - my) ** 2 for v in y) / (ny - 1)
    se2 = vx / nx + vy / ny
    d = mx - my
    if se2 <= 0:
        return d, 0.0, math.inf if d else 0.0, 0.0 if d else 1.0
    dof = se2 ** 2 / ((vx / nx) ** 2 / (nx - 1) + (vy / ny) ** 2 / (ny - 1))
    t = d / math.sqrt(se2)
    return d, stats.t_quantile_975(dof) * math.sqrt(se2), t, stats.t_two_sided_p(t, dof)


def compare_collected(folder, params, world):
    out = []
    try:
        with open(os.path.join(folder, "results.csv"), newline="") as f:
            for r in csv.DictReader(f):
                if r["params"] == params and r["world"] == world and r.get("ok", "1") in ("1", "true"):
                    out.append(float(r["collected"]))
    except (OSError, ValueError, KeyError) as e:
        fail(f"{folder}/results.csv: {e}")
    return out


def main(argv):
    args = argv[1:]
    opts = {"--video": None, "--evolve": None}
    rest = []
    while args:
        a = args.pop(0)
        if a in opts:
            if not args:
                fail(f"{a} needs a value")
            opts[a] = args.pop(0)
        else:
            rest.append(a)
    if len(rest) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    folder, grid_folder, out = rest
    video, evolve = opts["--video"], opts["--evolve"]
    summary, paired, emergent = read_compare(folder)
    grid = grid_collected(grid_folder)
    stats = load_swap_report()
    params = summary[0]["params"]
    reference = summary[0]["world"]
    worlds = [r["world"] for r in summary]
    if "iant" not in worlds:
        fail(f"{folder}: no world named iant (worlds/iant.yaml) among {', '.join(worlds)}")
    e = emergent.get(params, {}).get("iant")
    if e is None:
        fail(f"{folder}/emergent.json: no emergent errors for iant")
    by_world = {r["world"]: r for r in summary}
    pair = {r["world"]: r for r in paired if r["params"] == params}
    here = os.path.dirname(os.path.abspath(out))
    rel = lambda path: os.path.relpath(path, here)
    grid_mean = sum(grid) / len(grid)

    lines = ["# What the main job found", ""]
    lines.append(f"A genome evolved in the error-free iAnt grid (`worlds/iant-grid.yaml`, the study's GA at the study's size"
                 + (f": `{evolve}`" if evolve else "") + f"), run for an hour on {len(grid)} layouts of that grid "
                 f"(`formica evaluate`) and on {by_world[reference]['n']} layouts, the same in both, on the clean reference "
                 f"robot (`{reference}`) and in the iAnt world (`iant`), whose errors emerge from the real robot's "
                 f"mechanisms (`formica compare`: [report]({rel(os.path.join(folder, 'report.md'))})).")
    lines += ["", "| world | layouts | collected per hour (mean ± 95% CI) | against the grid (Welch, ± 95% CI) | p |",
              "|---|---|---|---|---|"]
    h_grid = stats.t_quantile_975(len(grid) - 1) * math.sqrt(sum((v - grid_mean) ** 2 for v in grid) / (len(grid) - 1) / len(grid))
    lines.append(f"| iant-grid | {len(grid)} | {grid_mean:.1f} ± {h_grid:.1f} | — | |")
    gaps = {}
    for w in worlds:
        r = by_world[w]
        x = compare_collected(folder, params, w)
        if len(x) < 2:
            lines.append(f"| {w} | {len(x)} | {float(r['mean']):.1f} | (too few) | |")
            continue
        d, h, t, p = welch(x, grid, stats)
        gaps[w] = (d, h, p)
        lines.append(f"| {w} | {len(x)} | {float(r['mean']):.1f} ± {float(r['ci95'] or 0):.1f} | "
                     f"{d:+.1f} ± {h:.1f} ({100 * d / grid_mean:+.1f}%) | {p:.3g} |")
    lines.append("")
    if "iant" in gaps:
        d, h, p = gaps["iant"]
        sign = "less" if d < 0 else "more"
        settled = d - h > 0 or d + h < 0
        lab = (f"The lab saw simulated teams collect several times what its physical teams did "
               f"([docs/iant-robot.md]({rel(os.path.join(REPO, 'docs', 'iant-robot.md'))})): ")
        if not settled:
            verdict = "these layouts show no gap of that kind."
        elif d < 0:
            verdict = "a gap of the lab's sign" + (", far smaller than the lab's." if abs(d) < 0.5 * grid_mean else ".")
        else:
            verdict = "here the gap has the opposite sign to the lab's."
        lines.append(f"**The gap.** In the iAnt world the team collects {abs(d):.1f} {sign} per hour than in the "
                     f"error-free grid ({100 * abs(d) / grid_mean:.0f}% {sign}; "
                     + ("the interval excludes no difference" if settled else
                        "but the interval includes no difference: these layouts do not settle the sign")
                     + "). " + lab + verdict)
    q = pair.get("iant")
    if q is not None and reference != "iant":
        d, h = float(q["mean_difference"]), float(q["ci95"])
        lines += ["", f"**What the errors cost.** On the same layouts, the iAnt world collects {d:+.1f} ± {h:.1f} per hour "
                  f"against the clean robot (`{reference}`; paired t = {float(q['t']):.2f}, p = {float(q['p']):.3g}): "
                  "the cost of the iAnt's own errors, the body and the physics being the same."]
    lines.append("")
    figs = figures(e)
    within = sum(1 for f in figs if f[4])
    measured = sum(1 for f in figs if f[4] is not None)
    lines.append(f"**The errors.** {within} of the {len(figs)} figures the lab measured lie within their tolerance "
                 f"({measured} could be measured on these layouts; the lab's lines at each bin's middle, "
                 "tolerances as docs/iant-world.md sets them):")
    lines += ["", "| figure | iant.yaml | the lab | tolerance | within |", "|---|---|---|---|---|"]
    for label, v, lab, tol, ok in figs:
        lines.append(f"| {label} | {v} | {lab} | {tol} | {'–' if ok is None else 'yes' if ok else '**no**'} |")
    lines.append("")
    lines.append("**Each axis.** The lab's lines differ by axis (its travel error along y is about twice that "
                 "along x at 5 m); the check above scores travel only as the rms of its axes, and neither error "
                 "below 2 m or beyond 5 m. Each axis of both, against the lab's line at the bin's middle, marked "
                 "fitted (a figure of the check, which the world's fit chased) or out of sample:")
    lines += ["", "| error | axis | bin | iant.yaml (cm) | the lab (cm) | off | events | fitted |",
              "|---|---|---|---|---|---|---|---|"]
    for name, lo, axis, v, lab, n, scored in per_axis(e):
        off = "–" if v is None or lab <= 0 else f"{100 * (v / lab - 1):+.0f}%"
        lines.append(f"| {name} | {axis} | {lo}–{lo + 1} m | {'–' if v is None else f'{v:.1f}'} | {lab:.1f} | {off} | {n} | "
                     f"{'yes' if scored else 'no: out of sample'} |")
    lines.append("")
    png = os.path.join(folder, "compare.png")
    if os.path.exists(png):
        lines += [f"![collected per world]({rel(png)})", ""]
    if video:
        lines += [f"A stretch of the iAnt world's run: [{os.path.basename(video)}]({rel(video)}).", ""]
    text = "\n".join(lines)
    try:
        fd, tmp = tempfile.mkstemp(dir=here, prefix=os.path.basename(out) + ".tmp.")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, out)
    except OSError as err:
        fail(f"cannot write {out}: {err}")
    print(text)


if __name__ == "__main__":
    main(sys.argv)
