#!/usr/bin/env python3
"""Figures and report.md of a `formica experiment` folder.

    plot_experiment.py DIR

Reads DIR/tables/*.csv and DIR/tables/experiment.json (written by formica) and
writes DIR/figures/*.png and DIR/report.md. Needs matplotlib (Debian's
python3-matplotlib)."""

import csv
import json
import math
import os
import sys

try:  # without matplotlib the report is still written, and the figures' failure said
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
except ImportError as e:
    plt = None
    NO_MATPLOTLIB = str(e)

KEY = ["site_fidelity_rate", "pheromone_following_rate", "pheromone_laying_rate", "informed_search_decay"]
SYMBOL = {
    "site_fidelity_rate": "λ_sf",
    "pheromone_following_rate": "λ_fp",
    "pheromone_laying_rate": "λ_lp",
    "informed_search_decay": "λ_id",
}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x not in ("", None) else float("nan")


def save(fig, path):
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)  # atomic, like every formica output
    plt.close(fig)


def fitness_figure(rows, cond, path):
    rows = [r for r in rows if r["condition"] == cond]
    g = [int(r["generation"]) for r in rows]
    fig = plt.figure(figsize=(8, 7))
    top = fig.add_subplot(3, 1, 1)
    for col, label in (("best_per_eval", "best team"), ("mean_per_eval", "population mean")):
        y = [num(r[col]) for r in rows]
        ci = [num(r[col.replace("_per_eval", "_ci95")]) for r in rows]
        top.plot(g, y, label=label)
        if not any(math.isnan(c) for c in ci):
            top.fill_between(g, [a - b for a, b in zip(y, ci)], [a + b for a, b in zip(y, ci)], alpha=0.2)
    top.set_xlabel("generation")
    top.set_ylabel("resources collected\nper evaluation")
    top.set_title(f"GA fitness, condition {cond} (mean over replicates, 95% interval)")
    top.legend()
    for k, key in enumerate(KEY):
        ax = fig.add_subplot(3, 2, 3 + k)
        ax.plot(g, [num(r[key]) for r in rows], color="C%d" % (k + 2))
        ax.set_xlabel("generation")
        ax.set_ylabel(SYMBOL[key] + (" (per turn)" if key == "informed_search_decay" else " (per neighbour)"))
    save(fig, path)


def sweep_figure(res, cond_of, x_key, fixed_key, xlabel, path, title):
    fig, ax = plt.subplots(figsize=(6, 4))
    for col, label in (("", "final mean genome"), ("best_genome_", "final best genome")):
        pts = []
        for r in res:
            if num(r[fixed_key]) == 0:
                pts.append((num(r[x_key]), num(r[col + "mean"]), num(r[col + "ci95"])))
        pts.sort()
        err = [0 if math.isnan(p[2]) else p[2] for p in pts]
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=err, marker="o", capsize=4, label=label)
    ax.legend()
    ax.set_xlabel(xlabel)
    ax.set_ylabel("resources collected per evaluation")
    ax.set_title(title)
    ax.set_ylim(bottom=0)
    save(fig, path)


def curves_figure(params, curves, path):
    means = {}
    for r in params:
        means.setdefault(r["condition"], {})[r["parameter"]] = num(r["mean"])
    c = list(range(9))
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for cond in curves:
        p = means[cond]
        axes[0].plot(c, [1 - math.exp(-p["site_fidelity_rate"] * (k + 1)) for k in c], marker=".", label=cond)
        axes[1].plot(c, [1 - math.exp(-p["pheromone_laying_rate"] * (k + 1)) for k in c], marker=".", label=cond)
        axes[2].plot(c, [math.exp(-p["pheromone_following_rate"] * (k + 1)) for k in c], marker=".", label=cond)
        t = list(range(21))
        axes[3].plot(t, [math.exp(-p["informed_search_decay"] * k) for k in t], label=cond)
    axes[0].set_title("site fidelity F(c; λ_sf)")
    axes[1].set_title("lay pheromone F(c; λ_lp)")
    axes[2].set_title("follow pheromone e^(−λ_fp (c+1))")
    axes[3].set_title("informed turn spread e^(−λ_id t)")
    for ax in axes[:3]:
        ax.set_xlabel("c, detected neighbours")
        ax.set_ylabel("probability")
        ax.set_ylim(0, 1.02)
    axes[3].set_xlabel("t, informed turns made")
    axes[3].set_ylabel("share of the extra spread (4π − ω)")
    axes[3].set_ylim(0, 1.02)
    axes[0].legend(fontsize=7)
    save(fig, path)


def stars(p):
    return "***" if p < 0.001 else "**" if p < 0.01 else "*" if p < 0.05 else "n.s."


def swap_figure(swap, baseline, path):
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(swap) + 2), 4.5))
    x = list(range(len(swap)))
    w = 0.38
    for k, (col, sd, label) in enumerate(((
            "mean_baseline_genome", "sd_baseline_genome", f"genome evolved in {baseline}"), (
            "mean_evolved_genome", "sd_evolved_genome", "genome evolved in that world"))):
        ys = [num(r[col]) for r in swap]
        es = [1.96 * num(r[sd]) / math.sqrt(num(r["n"])) for r in swap]
        ax.bar([i + (k - 0.5) * w for i in x], ys, w, yerr=es, capsize=3, label=label)
    top = max(max(num(r["mean_baseline_genome"]), num(r["mean_evolved_genome"])) for r in swap)
    for i, r in enumerate(swap):
        ax.text(i, top * 1.05, stars(num(r["p"])), ha="center", fontsize=9)
    ax.set_xticks(x)
    ax.set_xticklabels([r["world"] for r in swap], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("resources collected per evaluation")
    ax.set_ylim(0, top * 1.3)
    ax.set_title("parameter swapping (mean, 95% interval; two-sample t-test: *** p<0.001, ** p<0.01, * p<0.05)")
    ax.legend(fontsize=8, loc="upper right", ncol=2)
    save(fig, path)


def table(rows, cols, fmt=None):
    fmt = fmt or {}
    out = ["| " + " | ".join(h for h, _ in cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        cells = []
        for _, c in cols:
            v = r[c]
            f = fmt.get(c)
            cells.append(f(v) if f else v)
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def main():
    d = sys.argv[1]
    t = os.path.join(d, "tables")
    f = os.path.join(d, "figures")
    os.makedirs(f, exist_ok=True)
    meta = json.load(open(os.path.join(t, "experiment.json")))
    gens = read(os.path.join(t, "generations.csv"))
    res = read(os.path.join(t, "resources_vs_error.csv"))
    params = read(os.path.join(t, "parameters.csv"))
    swap = read(os.path.join(t, "swap.csv"))
    swap_all_path = os.path.join(t, "swap_all.csv")
    swap_all = read(swap_all_path) if os.path.exists(swap_all_path) else []
    for r in swap_all:
        lo, hi = r["pct_ci95_low"], r["pct_ci95_high"]
        r["pct_interval"] = "[%.2f, %.2f]" % (float(lo), float(hi)) if lo and hi else ""
        r["pairs_won"] = f"{r['pairs_evolved_better']} of {r['pairs']}"
    conditions = [r["condition"] for r in res]

    two = lambda v: "%.2f" % float(v) if v else ""
    pval = lambda v: "%.2g" % float(v)
    keyrows = [r for r in params if r["parameter"] in KEY + ["search_give_up", "travel_give_up", "pheromone_decay_rate"]]
    lines = [
        f"# Experiment {meta['name']}",
        "",
        f"Experiment file `{meta['experiment_file']}`, world `{meta['world_file']}`, seed {meta['seed']}. "
        f"{meta['replicates']} {meta['optimizer'].upper()} replicates per condition, each {meta['population']} teams x "
        f"{meta['generations']} generations x {meta['evaluations']} layouts. Each replicate's final mean genome is "
        f"re-evaluated on the same {meta['validation_layouts']} fresh layouts in its own world, and so is its final best "
        "genome; the tables below give the mean and 95% interval over replicates. Swap test: in each error world, the genome evolved in "
        f"`{meta['baseline']}` and the genome evolved in that world (each the replicate best on the validation layouts) "
        f"on the same {meta['swap_layouts']} layouts; two-sample t-test with pooled variance (Welch and paired in "
        "tables/swap.csv).",
        "",
        "## Resources collected versus error",
        "",
        table(res, [("condition", "condition"), ("σ (cells)", "positional_sigma_cells"), ("reading", "sigma_reading"),
                    ("d_e", "detection_miss_rate"), ("replicates", "replicates"), ("mean genome", "mean"),
                    ("95% ±", "ci95"), ("best genome", "best_genome_mean"), ("95% ± ", "best_genome_ci95")],
              {"mean": two, "ci95": two, "best_genome_mean": two, "best_genome_ci95": two}),
        "",
        "![](figures/resources_vs_positional_error.png)",
        "",
        "![](figures/resources_vs_detection_error.png)",
        "",
        "## Parameter swapping",
        "",
        table(swap, [("world", "world"), (f"{meta['baseline']} genome", "mean_baseline_genome"),
                     ("evolved genome", "mean_evolved_genome"), ("difference %", "pct_difference"), ("t", "t"),
                     ("dof", "dof"), ("p", "p")],
              {"mean_baseline_genome": two, "mean_evolved_genome": two, "pct_difference": two, "t": two, "p": pval}),
        "",
        "![](figures/swap.png)" if swap else "",
        "",
        "## Parameter swapping over all replicates",
        "",
        f"In each error world, every replicate's final mean genome of that world against every replicate's of "
        f"`{meta['baseline']}`, on the same {meta['swap_layouts']} layouts (not one chosen genome each). Difference = "
        "mean of the world's replicate means minus the baseline's (= the mean over the replicate pairs); 95% "
        "interval: Welch's two-sample t-interval over the two sets of replicate means (docs/experiments.md); "
        "per pair in tables/swap_pairs.csv.",
        "",
        table(swap_all, [("world", "world"), ("replicates", "replicates"), (f"{meta['baseline']} genomes", "mean_baseline_genomes"),
                         ("evolved genomes", "mean_evolved_genomes"), ("difference", "difference"),
                         ("difference %", "pct_difference"), ("95% interval %", "pct_interval"), ("p (Welch)", "welch_p"),
                         ("pairs won", "pairs_won")],
              {"mean_baseline_genomes": two, "mean_evolved_genomes": two, "difference": two, "pct_difference": two,
               "welch_p": lambda v: pval(v) if v else ""}) if swap_all else "",
        "",
        "## Evolved parameters (final mean genomes, mean over replicates)",
        "",
        table(keyrows, [("condition", "condition"), ("parameter", "parameter"), ("mean", "mean"), ("sd", "sd")],
              {"mean": lambda v: "%.4g" % float(v), "sd": lambda v: "%.3g" % float(v)}),
        "",
        "![](figures/fc_curves.png)",
        "",
        "## Fitness over generations",
        "",
    ]
    for cond in conditions:
        lines += [f"![](figures/fitness_{cond}.png)", ""]
    tmp = os.path.join(d, "report.md.tmp")
    with open(tmp, "w") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(d, "report.md"))

    # The figures after the report: one that fails costs itself only (exit 1, each named).
    figures = [(f"fitness_{cond}.png", lambda path, cond=cond: fitness_figure(gens, cond, path)) for cond in conditions]
    figures += [
        ("resources_vs_positional_error.png", lambda path: sweep_figure(
            res, None, "positional_sigma_cells", "detection_miss_rate", "positional error σ (cells of 10/90 m)", path,
            "resources vs positional error")),
        ("resources_vs_detection_error.png", lambda path: sweep_figure(
            res, None, "detection_miss_rate", "positional_sigma_cells", "detection error d_e (miss probability)", path,
            "resources vs detection error")),
        ("fc_curves.png", lambda path: curves_figure(params, meta["curves"], path)),
    ]
    if swap:
        figures.append(("swap.png", lambda path: swap_figure(swap, meta["baseline"], path)))
    failed = []
    for name, draw in figures:
        if plt is None:
            failed.append(f"{name}: matplotlib is missing ({NO_MATPLOTLIB})")
            continue
        try:
            draw(os.path.join(f, name))
        except Exception as e:  # noqa: BLE001 - any failure is the figure's alone
            failed.append(f"{name}: {type(e).__name__}: {e}")
    if failed:
        print("plot_experiment.py: the report is written; these figures failed:\n  " + "\n  ".join(failed), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
