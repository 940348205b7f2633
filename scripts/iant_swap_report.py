#!/usr/bin/env python3
"""The tables of scripts/iant_swap.sh: the swap in the iAnt world and the rank test.

Usage: iant_swap_report.py OUT [--figures]   (the folder iant_swap.sh wrote)

Prints markdown:
- the grid's own swap (the prediction): from OUT/grid/tables/swap.csv and swap_all.csv;
- the swap in worlds/iant.yaml, on the layouts (a) to (d) all ran: per genome the mean
  collected per hour with its 95% t-interval, and against (a) the percentage difference,
  the paired difference by layout with its 95% t-interval, the two-sample t-test (pooled
  variance, as the study reported its swap) and the paired t-test by layout; where (e), the
  seeded GA's genome, ran, a second table of every genome on (e)'s layouts;
- the rank test: Spearman's rho of each grid's scores with the iAnt world's over the
  genomes (and, where (d)'s per-generation genomes are among them, over the others alone
  and over (d)'s alone),
  with a 95% interval by Fisher's z with the standard error 1.06 / sqrt(n - 3) (Fieller,
  Hartley and Pearson 1957).
With --figures (matplotlib): OUT/swap.png (each genome's mean in the iAnt world with its
95% interval, and the paired difference of each from (a)) and OUT/rank.png (each grid's score of every genome against the iAnt world's).
"""
import csv
import glob
import json
import math
import os
import statistics
import sys

import scipy.stats

# Student's t and Spearman's rho are SciPy's (Debian's python3-scipy); the functions below only
# give them the shapes this report uses, and the answers for no spread at all.


def t_two_sided_p(t, dof):
    """Two-sided p of Student's t with dof degrees of freedom."""
    if not math.isfinite(t):
        return 0.0
    return float(2 * scipy.stats.t.sf(abs(t), dof))


def t_quantile_975(dof):
    """The 0.975 quantile of Student's t."""
    return float(scipy.stats.t.ppf(0.975, dof))


def _no_spread(difference):
    """t where the spread is zero: 0 for no difference, else an infinite t."""
    return 0.0 if difference == 0 else math.copysign(math.inf, difference)


def ttest_ind(x, y):
    """Two-sample t with pooled variance (as the study reported its swap): (t, dof, p)."""
    dof = len(x) + len(y) - 2
    if statistics.pvariance(x) == 0 and statistics.pvariance(y) == 0:
        t = _no_spread(statistics.fmean(x) - statistics.fmean(y))
        return t, dof, t_two_sided_p(t, dof)
    r = scipy.stats.ttest_ind(x, y, equal_var=True)
    return float(r.statistic), dof, float(r.pvalue)


def ttest_rel(x, y):
    """Paired t: (t, dof, p)."""
    d = [a - b for a, b in zip(x, y)]
    if statistics.pvariance(d) == 0:
        t = _no_spread(statistics.fmean(d))
        return t, len(d) - 1, t_two_sided_p(t, len(d) - 1)
    r = scipy.stats.ttest_rel(x, y)
    return float(r.statistic), len(d) - 1, float(r.pvalue)


def ranks(xs):
    """Ranks 1..n, ties given their mean rank."""
    return [float(r) for r in scipy.stats.rankdata(xs)]


def spearman(x, y):
    """Spearman's rho and its two-sided p (SciPy's: the t approximation); NaN where a side is constant."""
    if len(set(x)) < 2 or len(set(y)) < 2:
        return float("nan"), float("nan")
    r = scipy.stats.spearmanr(x, y)
    return float(r.correlation), float(r.pvalue)


NAMES = {"a": "(a) error-free grid", "b": "(b) grid, the lab's measured errors",
         "c": "(c) grid calibrated from iant.yaml", "d": "(d) evolved in iant.yaml",
         "e": "(e) evolved in iant.yaml from (a), (b) and (c)"}


def collected(path):
    """Collected per evaluation by replicate index (completed evaluations only)."""
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            if row.get("ok", "1") == "1":
                out[int(row["replicate"])] = float(row["collected"])
    return out


def swap_runs(folder, keys="abcd"):
    """Each genome's collected per layout in the swap: its folder's evaluations.csv and those of
    its parts (part-K/, run with evaluate --first-replicate K), by replicate index."""
    runs = {}
    for k in keys:
        tables = [os.path.join(folder, k, "evaluations.csv")] + sorted(
            glob.glob(os.path.join(folder, k, "*", "evaluations.csv")))
        held = {}
        for t in tables:
            if os.path.exists(t):
                held.update(collected(t))
        if held:
            runs[k] = held
    return runs


def mean_ci(xs):
    n = len(xs)
    m = sum(xs) / n
    if n < 2:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, sd, t_quantile_975(n - 1) * sd / math.sqrt(n)


def common_layouts(runs):
    """The layouts every genome in `runs` ran (the same seeds: paired), in order."""
    return sorted(set.intersection(*(set(r) for r in runs.values())))


def swap_table(runs):
    """The swap's table: each genome in `runs` (with "a") on the layouts all of them ran (the
    same seeds: paired), against (a)."""
    common = common_layouts(runs)
    runs = {k: {i: r[i] for i in common} for k, r in runs.items()}
    lines = ["| genome | n | collected per hour (mean ± 95% CI) | sd | vs (a) | paired difference (95% CI) | "
             "two-sample t (dof), p | paired t (dof), p |",
             "|---|---|---|---|---|---|---|---|"]
    base = runs["a"]
    for k, r in runs.items():
        xs = [r[i] for i in sorted(r)]
        m, sd, ci = mean_ci(xs)
        if k == "a":
            lines.append(f"| {NAMES[k]} | {len(xs)} | {m:.1f} ± {ci:.1f} | {sd:.1f} | — | — | — | — |")
            continue
        b = [base[i] for i in sorted(base)]
        mb = sum(b) / len(b)
        if len(xs) < 2:  # one layout: a difference, no test
            lines.append(f"| {NAMES[k]} | {len(xs)} | {m:.1f} | — | {100 * (m - mb) / mb:+.1f}% | n < 2 | n < 2 | n < 2 |")
            continue
        t2, dof2, p2 = ttest_ind(xs, b)
        both = sorted(set(r) & set(base))
        tp, dofp, pp = ttest_rel([r[i] for i in both], [base[i] for i in both])
        # The paired difference per layout, with its t-interval, in collected and in % of (a)'s mean.
        dm, _, dci = mean_ci([r[i] - base[i] for i in both])
        lines.append(f"| {NAMES[k]} | {len(xs)} | {m:.1f} ± {ci:.1f} | {sd:.1f} | {100 * (m - mb) / mb:+.1f}% | "
                     f"{dm:+.1f} ± {dci:.1f} ({100 * (dm - dci) / mb:+.1f}% to {100 * (dm + dci) / mb:+.1f}%) | "
                     f"{t2:.2f} ({dof2}), {p2:.3g} | {tp:.2f} ({dofp}), {pp:.3g} |")
    return "\n".join(lines) + "\n"


def swap_in_iant(out):
    folder = os.path.join(out, "iant")
    runs = swap_runs(folder)
    if "a" not in runs:
        return "No swap in worlds/iant.yaml yet (OUT/iant/a/evaluations.csv is missing).\n"
    text = swap_table(runs)
    # (e), a GA in the iAnt world whose first population held the three grid genomes, where it
    # ran: every genome on (e)'s layouts.
    more = swap_runs(folder, "abcde")
    if "e" in more:
        text += "\nWith (e), on the layouts it ran:\n\n" + swap_table(more)
    return text


def grid_swap(out):
    lines = []
    path = os.path.join(out, "grid", "tables", "swap.csv")
    if os.path.exists(path):
        lines += ["The study's swap in each grid (its best replicate's genome against (a)'s, in that grid, "
                  "on the experiment's swap layouts):", "",
                  "| grid | (a)'s genome | own genome | difference | t (dof), p | paired t, p |", "|---|---|---|---|---|---|"]
        with open(path) as f:
            for r in csv.DictReader(f):
                lines.append(f"| {r['world']} | {float(r['mean_baseline_genome']):.1f} | {float(r['mean_evolved_genome']):.1f} | "
                             f"{float(r['pct_difference']):+.1f}% | {float(r['t']):.2f} ({r['dof']}), {float(r['p']):.3g} | "
                             f"{float(r['paired_t']):.2f}, {float(r['paired_p']):.3g} |")
        lines.append("")
    path = os.path.join(out, "grid", "tables", "swap_all.csv")
    if os.path.exists(path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
        if rows:
            lines += ["Over all replicates (every replicate's final mean genome against every one of (a)'s, "
                      "`tables/swap_all.csv`):", "",
                      "| grid | replicates | layouts | (a)'s genomes | own genomes | difference (95% CI) | Welch t (dof), p | pairs won |",
                      "|---|---|---|---|---|---|---|---|"]
            for r in rows:
                f = {k: float(r[k]) for k in ("mean_baseline_genomes", "mean_evolved_genomes", "pct_difference",
                                               "pct_ci95_low", "pct_ci95_high", "welch_t", "welch_dof", "welch_p")}
                lines.append(f"| {r['world']} | {r['replicates']} | {r['layouts']} | {f['mean_baseline_genomes']:.1f} | "
                             f"{f['mean_evolved_genomes']:.1f} | {f['pct_difference']:+.1f}% [{f['pct_ci95_low']:+.1f}, "
                             f"{f['pct_ci95_high']:+.1f}] | {f['welch_t']:.2f} ({f['welch_dof']:.1f}), {f['welch_p']:.3g} | "
                             f"{r['pairs_evolved_better']} of {r['pairs']} |")
            lines.append("")
    return "\n".join(lines) + "\n"


def rank_test(out):
    folder = os.path.join(out, "rank")
    listing = os.path.join(folder, "genomes.txt")
    if not os.path.exists(listing):
        return "No rank test yet.\n"
    with open(listing) as f:
        genomes = [line.strip() for line in f if line.strip()]
    scores = {w: [] for w in ("iant-grid", "iant-grid-measured", "iant-grid-calibrated", "iant")}
    used = []
    for i, g in enumerate(genomes, 1):
        row = {}
        for w in scores:
            p = os.path.join(folder, f"{i}.{w}.json")
            if os.path.exists(p):
                with open(p) as f:
                    row[w] = json.load(f)["mean"]
        if len(row) == len(scores):
            used.append(g)
            for w in scores:
                scores[w].append(row[w])
    # Over every genome, over the grid GAs' finals and the shipped files alone (without
    # (d)'s per-generation genomes, rank/d-genomes/, whose skills range far wider), and over
    # (d)'s alone (the two groups apart, so a correlation that only separates them shows).
    subsets = [("every genome", list(range(len(used))))]
    alike = [k for k, g in enumerate(used) if "/rank/d-genomes/" not in g]
    if len(alike) < len(used):
        subsets.append(("the grid GAs' finals and the shipped files", alike))
        subsets.append(("(d)'s per-generation genomes", [k for k in range(len(used)) if k not in alike]))
    lines = []
    for label, ks in subsets:
        n = len(ks)
        lines += [f"Rank test over {n} genomes, {label} (each grid's mean score against the iAnt world's):", "",
                  "| grid | Spearman rho | 95% CI | p |", "|---|---|---|---|"]
        for w in ("iant-grid", "iant-grid-measured", "iant-grid-calibrated"):
            if n < 4:
                break
            rho, p = spearman([scores[w][k] for k in ks], [scores["iant"][k] for k in ks])
            z, se = math.atanh(max(min(rho, 0.999999), -0.999999)), 1.06 / math.sqrt(n - 3)
            lo, hi = math.tanh(z - 1.96 * se), math.tanh(z + 1.96 * se)
            lines.append(f"| {w} | {rho:.3f} | [{lo:.3f}, {hi:.3f}] | {p:.3g} |")
        lines.append("")
    lines += ["| genome | iant-grid | measured | calibrated | iAnt world |", "|---|---|---|---|---|"]
    for k, g in enumerate(used):
        lines.append(f"| {g} | " + " | ".join(f"{scores[w][k]:.1f}" for w in scores) + " |")
    return "\n".join(lines) + "\n"


def figures(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    folder = os.path.join(out, "iant")
    runs = swap_runs(folder)
    if runs:
        # On the layouts every genome ran: each genome's mean, and its paired difference from (a).
        common = common_layouts(runs)
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.4), gridspec_kw={"width_ratios": [4, 3]})
        labels = [NAMES[k].split(" ", 1)[1].replace(", ", ",\n").replace(" from ", "\nfrom ").replace(" in ", "\nin ")
                  for k in runs]
        for x, (k, r) in enumerate(runs.items()):
            m, _, ci = mean_ci([r[i] for i in common])
            ax.errorbar([x], [m], yerr=[ci] if math.isfinite(ci) else None, fmt="o", capsize=4, color=f"C{x}")
        ax.set_xticks(range(len(runs)), labels, fontsize=7)
        ax.set_ylabel("collected per hour in iant.yaml")
        ax.set_title(f"Each genome in the iAnt world, {len(common)} layouts (95% CI)", fontsize=9)
        if "a" in runs and len(common) > 1:
            base = sum(runs["a"][i] for i in common) / len(common)
            others = [k for k in runs if k != "a"]
            pct = {}  # each genome's mean paired difference from (a), % of (a)'s mean
            for x, k in enumerate(others):
                m, _, ci = mean_ci([runs[k][i] - runs["a"][i] for i in common])
                pct[k] = 100 * m / base
                bx.errorbar([x], [pct[k]], yerr=[100 * ci / base], fmt="o", capsize=4,
                            color=f"C{list(runs).index(k)}")
            bx.axhline(0, color="grey", lw=0.8)
            bx.set_xticks(range(len(others)), [labels[list(runs).index(k)] for k in others], fontsize=7)
            bx.set_ylabel("paired difference from (a), % of (a)")
            bx.set_title("Against the error-free grid's genome (95% CI)", fontsize=9)
            if "d" in others:  # (d) lies far below: its own scale would hide the others' intervals
                lo = min([pct[k] for k in others if k != "d"], default=0)
                bx.set_ylim(min(-10, lo - 5), 10)
                bx.annotate(f"(d): {pct['d']:+.1f}%,\noff the scale", xy=(others.index("d"), -9), fontsize=7, ha="center")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "swap.png"), dpi=110)
        plt.close(fig)
    folder = os.path.join(out, "rank")
    listing = os.path.join(folder, "genomes.txt")
    if os.path.exists(listing):
        with open(listing) as f:
            n = len([line for line in f if line.strip()])
        fig, ax = plt.subplots(figsize=(5, 4))
        for w, mark in (("iant-grid", "o"), ("iant-grid-measured", "s"), ("iant-grid-calibrated", "^")):
            xs, ys = [], []
            for i in range(1, n + 1):
                a, b = os.path.join(folder, f"{i}.{w}.json"), os.path.join(folder, f"{i}.iant.json")
                if os.path.exists(a) and os.path.exists(b):
                    with open(a) as fa, open(b) as fb:
                        xs.append(json.load(fa)["mean"])
                        ys.append(json.load(fb)["mean"])
            ax.scatter(xs, ys, marker=mark, label=w, alpha=0.7)
        ax.set_xlabel("score in the grid stand-in")
        ax.set_ylabel("score in the iAnt world")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "rank.png"), dpi=110)
        plt.close(fig)


def main():
    args = [a for a in sys.argv[1:] if a != "--figures"]
    if len(args) != 1:
        sys.exit(__doc__)
    out = args[0]
    if "--figures" in sys.argv:
        figures(out)
    print("## The grid's prediction\n")
    print(grid_swap(out))
    print("## The swap in worlds/iant.yaml\n")
    print(swap_in_iant(out))
    print("## Which stand-in ranks genomes like the iAnt world\n")
    print(rank_test(out))


if __name__ == "__main__":
    main()
