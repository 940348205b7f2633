#!/usr/bin/env python3
"""The lab's error profiles of a physics world against the lab's lines (docs/iant-world.md).

Usage: plot_profiles.py EVALUATE.json OUT.png [TITLE]
       plot_profiles.py COMPARE/emergent.json#PARAMS/WORLD OUT.png [TITLE]
EVALUATE.json is the output of `formica evaluate --format json` on a physics world; or
`formica compare`'s emergent.json with the parameter set's and the world's labels (as
in its tables) after '#'. Two
panels (localisation error, travel error): the measured sd per axis in each 1 m bin of
distance from the nest, at the bin's middle, with a 95% interval for an sd from n
normal errors (chi-square quantiles by the Wilson-Hilferty approximation), bins with
fewer than 3 events left out; and the lab's lines (docs/iant-robot.md, iAnt-Sim 2014)."""
import json
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The lab's sd per axis, cm, of distance d in cm (docs/iant-robot.md).
LAB = {
    "localisation_error": (lambda d: max(0.164 * d - 15.3, 0), lambda d: max(0.166 * d - 16.1, 0)),
    "travel_error": (lambda d: max(0.045 * d + 9.32, 0), lambda d: max(0.173 * d - 13.9, 0)),
}
Z975 = 1.959964


def chi2_quantile(k, z):
    """Wilson-Hilferty: the chi-square quantile with k degrees of freedom at normal quantile z."""
    return k * (1 - 2 / (9 * k) + z * math.sqrt(2 / (9 * k))) ** 3


def interval(sd, n):
    k = n - 1
    return sd * math.sqrt(k / chi2_quantile(k, Z975)), sd * math.sqrt(k / chi2_quantile(k, -Z975))


def panel(ax, bins, name, title):
    far = max(b["to_m"] for b in bins) if bins else 8
    ds = [0.05 * i for i in range(int(far / 0.05) + 1)]
    lab_x, lab_y = LAB[name]
    ax.plot(ds, [lab_x(100 * d) for d in ds], color="C0", lw=1.2, label="lab, x")
    ax.plot(ds, [lab_y(100 * d) for d in ds], color="C1", lw=1.2, ls="--", label="lab, y")
    for axis, colour, marker, shift in (("x", "C0", "o", -0.06), ("y", "C1", "s", 0.06)):
        xs, ys, lo, hi = [], [], [], []
        for b in bins:
            sd = b[f"sd_{axis}_m"]
            if sd is None or b["n"] < 3:
                continue
            a, c = interval(100 * sd, b["n"])
            xs.append(0.5 * (b["from_m"] + b["to_m"]) + shift)
            ys.append(100 * sd)
            lo.append(100 * sd - a)
            hi.append(c - 100 * sd)
        ax.errorbar(xs, ys, yerr=[lo, hi], fmt=marker, color=colour, capsize=3, ms=4, label=f"measured, {axis}")
    for b in bins:
        if b["n"] > 0:
            ax.annotate(f'n={int(b["n"])}', (0.5 * (b["from_m"] + b["to_m"]), 0.98), xycoords=("data", "axes fraction"),
                        ha="center", va="top", fontsize=7, color="grey")
    ax.set_xlabel("distance from the nest (m)")
    ax.set_ylabel("sd per axis (cm)")
    ax.set_title(title)
    ax.set_xlim(0, far)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="center left")


def main(path, out, title=""):
    path, _, pick = path.partition("#")
    data = json.load(open(path))
    if pick:
        params, _, world = pick.partition("/")
        if params not in data or world not in data[params]:
            sys.exit(f"{path}: no '{params}/{world}' (has: " +
                     ", ".join(f"{p}/{w}" for p in data for w in data[p]) + ")")
        e = data[params][world]
    else:
        e = data["emergent"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    panel(axes[0], e["localisation_error"], "localisation_error", "localisation error (find: estimated - true)")
    panel(axes[1], e["travel_error"], "travel_error", "travel error (arrival: true - target)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.text(0.01, 0.01, "n: events per bin; bars: 95% interval of the sd", fontsize=7, color="grey")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(*sys.argv[1:4])
