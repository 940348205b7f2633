#!/usr/bin/env python3
"""Figures of `formica compare`: resources collected per world (mean and 95% interval)
for each parameter set, and the paired differences to the reference world.
Usage: plot_compare.py DIR (reads DIR/summary.csv and DIR/paired.csv, writes DIR/compare.png)."""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    summary = list(csv.DictReader(open(f"{out}/summary.csv")))
    paired = list(csv.DictReader(open(f"{out}/paired.csv")))
    params = list(dict.fromkeys(r["params"] for r in summary))
    worlds = list(dict.fromkeys(r["world"] for r in summary))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / max(1, len(params))
    for k, p in enumerate(params):
        rows = {r["world"]: r for r in summary if r["params"] == p}
        xs = [i + k * width for i in range(len(worlds))]
        means = [float(rows[w]["mean"] or 0) for w in worlds]
        cis = [float(rows[w]["ci95"] or 0) for w in worlds]
        axes[0].bar(xs, means, width, yerr=cis, capsize=3, label=p)
        diffs = [r for r in paired if r["params"] == p]
        axes[1].errorbar([float(d["mean_difference"]) for d in diffs], [i + k * width for i in range(len(diffs))],
                         xerr=[float(d["ci95"] or 0) for d in diffs], fmt="o", capsize=3, label=p)
    axes[0].set_xticks([i + 0.4 - width / 2 for i in range(len(worlds))])
    axes[0].set_xticklabels(worlds, rotation=15)
    axes[0].set_ylabel("resources collected per evaluation")
    axes[0].set_title("per world (mean, 95% interval)")
    ref = worlds[0]
    axes[1].axvline(0, color="grey", lw=0.8)
    axes[1].set_yticks(range(len(worlds) - 1))
    axes[1].set_yticklabels(worlds[1:])
    axes[1].set_xlabel(f"paired difference to {ref}")
    axes[1].set_title("world - reference (mean, 95% interval)")
    if len(params) > 1:
        axes[0].legend()
    fig.tight_layout()
    fig.savefig(f"{out}/compare.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
