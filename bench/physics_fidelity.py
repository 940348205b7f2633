"""Paired differences of physics configurations against a reference (bench/physics_fidelity.sh).

  physics_fidelity.py OUT REFERENCE NAME...

Reads OUT/<name>/evaluations.csv (the same --seed and replicates in each) and
OUT/<name>/cpu.txt (user and system CPU seconds of the whole command), and prints, per
configuration, the mean of each quantity, the mean paired difference against the
reference with its 95% interval (Student's t over the seeds both evaluated), and the
CPU per evaluation. A failed evaluation drops its seed from the pairs of that
configuration.
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from iant_swap_report import t_quantile_975  # noqa: E402  (self-contained t quantile)

QUANTITIES = [
    ("collected", "collected"),
    ("pickup_error_mean_m", "pickup error (m)"),
    ("arrival_error_mean_m", "arrival error (m)"),
    ("robot_collisions", "robot collisions"),
    ("fence_collisions", "fence collisions"),
    ("detection_miss", "detection miss rate"),
    ("approach_failures", "approach failures"),
]
# The iAnt world's figures (docs/iant-world.md), where a run has them: the lab's tag and
# neighbour detection probabilities and, per 1 m bin of distance from the nest, the
# localisation error's sd per axis and the travel error's rms of the two axes' sd (cm),
# each evaluation's own.
IANT_QUANTITIES = [
    ("tag_detection_probability", "tag detection probability (searches)"),
    ("neighbour_detection_probability", "neighbour detection probability"),
] + [(f"localisation_sd_{a}_bin{b}", f"localisation sd {a}, {b}-{b + 1} m (cm)") for b in (2, 3, 4) for a in "xy"] + [
    (f"travel_rms_bin{b}", f"travel rms of the axes' sd, {b}-{b + 1} m (cm)") for b in (2, 3, 4)]


def ratio(num, den):
    return str(num / den) if den > 0 else "nan"


def axis_sd_cm(r, profile, b, a):
    n = float(r.get(f"{profile}_bin{b}_n") or 0)
    if n < 2:
        return float("nan")
    mean = float(r[f"{profile}_bin{b}_sum_{a}_m"]) / n
    return 100 * math.sqrt(max(float(r[f"{profile}_bin{b}_sq_{a}_m2"]) / n - mean * mean, 0.0))


def add_iant(r):
    """The iAnt figures of one evaluation's row (absent where the run has no profiles)."""
    if "localisation_error_bin2_n" not in r:
        return
    passes = float(r["tag_passes"]) - float(r.get("count_tag_passes") or 0)
    seen = float(r["tag_detections"]) - float(r.get("count_tag_detections") or 0)
    r["tag_detection_probability"] = ratio(seen, passes)
    r["neighbour_detection_probability"] = ratio(float(r["neighbours_counted"]), float(r["neighbours_true"]))
    for b in (2, 3, 4):
        for a in "xy":
            r[f"localisation_sd_{a}_bin{b}"] = str(axis_sd_cm(r, "localisation_error", b, a))
        tx, ty = axis_sd_cm(r, "travel_error", b, "x"), axis_sd_cm(r, "travel_error", b, "y")
        r[f"travel_rms_bin{b}"] = str(math.sqrt((tx * tx + ty * ty) / 2))


def load(out, name):
    rows = {}
    with open(os.path.join(out, name, "evaluations.csv")) as f:
        for r in csv.DictReader(f):
            ok = r["ok"].strip().lower() in ("1", "true", "yes")
            passes = float(r.get("tag_passes") or 0)
            r["detection_miss"] = str(1 - float(r["tag_detections"]) / passes) if passes > 0 else "nan"
            add_iant(r)
            rows[int(r["replicate"])] = r if ok else None
    with open(os.path.join(out, name, "cpu.txt")) as f:
        user, sys_s = (float(x) for x in f.read().split()[-2:])
    return rows, user + sys_s


def value(r, key):
    v = r.get(key, "")
    return float(v) if v not in ("", "nan") else float("nan")


def mean_ci(xs):
    xs = [x for x in xs if not math.isnan(x)]
    n = len(xs)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(xs) / n
    if n < 2:
        return m, float("nan"), n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, t_quantile_975(n - 1) * sd / math.sqrt(n), n


def main():
    out, ref_name, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    ref, ref_cpu = load(out, ref_name)
    ref_ok = sum(r is not None for r in ref.values())
    print(f"reference '{ref_name}': {ref_ok} of {len(ref)} evaluations ok, {ref_cpu / len(ref):.2f} s CPU per evaluation")
    for name in names:
        rows, cpu = load(out, name)
        seeds = sorted(s for s in rows if rows[s] is not None and ref.get(s) is not None)
        sets = open(os.path.join(out, name, "sets.txt")).read().strip()
        ok = sum(r is not None for r in rows.values())
        print(f"\n## {name}: {sets}")
        print(f"{ok} of {len(rows)} evaluations ok, {len(seeds)} pairs; CPU per evaluation {cpu / len(rows):.2f} s "
              f"({ref_cpu / len(ref) / (cpu / len(rows)):.2f}x the reference's speed)")
        print(f"| quantity | reference | {name} | paired difference [95% interval] | within zero's interval |")
        print("|---|---|---|---|---|")
        iant = bool(seeds) and "tag_detection_probability" in ref[seeds[0]]
        for key, label in QUANTITIES + (IANT_QUANTITIES if iant else []):
            a = [value(ref[s], key) for s in seeds]
            b = [value(rows[s], key) for s in seeds]
            d = [y - x for x, y in zip(a, b) if not (math.isnan(x) or math.isnan(y))]
            ma, _, _ = mean_ci(a)
            mb, _, _ = mean_ci(b)
            md, h, n = mean_ci(d)
            inside = "yes" if n > 1 and abs(md) <= h else ("no" if n > 1 else "-")
            print(f"| {label} | {ma:.4g} | {mb:.4g} | {md:+.4g} [{md - h:+.4g}, {md + h:+.4g}] (n {n}) | {inside} |")


if __name__ == "__main__":
    main()
