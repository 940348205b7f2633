#!/usr/bin/env python3
"""The tables of scripts/iant_ga_compare.sh: genomes on paired layouts, and paired t-tests.

Usage: iant_ga_report.py OUT [--versus a,b,c] [--pair X:Y ...] [--tables DIR] [--label NAME=TEXT ...]

OUT is the folder iant_ga_compare.sh wrote: a folder per genome, holding evaluations.csv files
(its parts', part-K/evaluations.csv) with a row per layout. A failed evaluation (ok = 0) is left
out, and so is its layout from every test that genome is in.

Prints markdown:
- per genome: the layouts it completed, its mean collected per hour with the 95% t-interval
  and its sd;
- paired tests: every genome against each genome of --versus (and those among themselves, in
  order), and each --pair X:Y (X against Y), on the layouts both completed: the mean of each,
  the paired difference per layout with its 95% t-interval, in resources and in % of the
  second genome's mean, and the paired t-test (SciPy's ttest_rel: t, dof, two-sided p).
With --tables DIR it writes DIR/layouts.csv (layout, then a column per genome: collected, empty
where it failed or did not run) and DIR/paired.csv (a row per test: the columns of the printed
table, unrounded), so every number printed is in a committed table.
Genome names r and e, and rN and eN (generation N's mean genome), get labels of issue 32's two
iAnt GAs; a, b and c those of issue 17's grid GAs; --label NAME=TEXT gives any other.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from iant_swap_report import mean_ci, swap_runs, ttest_rel  # noqa: E402

LABELS = {"a": "(a) grid GA, error-free", "b": "(b) grid GA, the lab's measured errors",
          "c": "(c) grid GA, calibrated", "r": "(r) iAnt GA from random genomes",
          "e": "(s) iAnt GA seeded from the grid"}



def fail(message):
    """Bad input: the message on stderr and exit code 2."""
    print(message, file=sys.stderr)
    sys.exit(2)

def label(name, extra):
    if name in extra:
        return extra[name]
    if name in LABELS:
        return LABELS[name]
    if len(name) > 1 and name[0] in "re" and name[1:].isdigit():
        return f"{LABELS[name[0]].split(' ', 1)[0]}, generation {int(name[1:])} mean"
    return name


def read_runs(out):
    """Collected per layout (replicate index) of each genome folder in OUT, completed ones only
    (iant_swap_report's reading of a swap run in parts, over every folder)."""
    return swap_runs(out, sorted(n for n in os.listdir(out) if os.path.isdir(os.path.join(out, n))))


def paired(x, y):
    """The paired test of x against y (dicts layout -> collected) on the layouts both hold."""
    both = sorted(set(x) & set(y))
    xs, ys = [x[i] for i in both], [y[i] for i in both]
    row = {"n": len(both), "mean_x": math.nan, "mean_y": math.nan, "difference": math.nan, "ci95": math.nan,
           "percent": math.nan, "percent_low": math.nan, "percent_high": math.nan, "t": math.nan, "dof": len(both) - 1,
           "p": math.nan}
    if not both:
        return row
    row["mean_x"], row["mean_y"] = sum(xs) / len(xs), sum(ys) / len(ys)
    d, _, ci = mean_ci([a - b for a, b in zip(xs, ys)])
    row["difference"], row["ci95"] = d, ci
    if row["mean_y"] != 0:
        row["percent"] = 100 * d / row["mean_y"]
        row["percent_low"] = 100 * (d - ci) / row["mean_y"]
        row["percent_high"] = 100 * (d + ci) / row["mean_y"]
    if len(both) >= 2:
        row["t"], row["dof"], row["p"] = ttest_rel(xs, ys)
    return row


def fmt(v, spec):
    return "—" if isinstance(v, float) and not math.isfinite(v) else format(v, spec)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--versus", default="a,b,c", help="comma-separated genomes every other is tested against")
    ap.add_argument("--pair", action="append", default=[], help="X:Y, X tested against Y (repeatable)")
    ap.add_argument("--tables", help="folder for layouts.csv and paired.csv")
    ap.add_argument("--label", action="append", default=[], help="NAME=TEXT (repeatable)")
    a = ap.parse_args(argv)
    runs = read_runs(a.out)
    if not runs:
        fail(f"iant_ga_report: no genome folder with evaluations in {a.out}")
    extra = {}
    for item in a.label:
        if "=" not in item:
            fail(f"iant_ga_report: --label {item!r} is not NAME=TEXT")
        k, v = item.split("=", 1)
        extra[k] = v
    versus = [v for v in a.versus.split(",") if v]
    for v in versus:
        if v not in runs:
            fail(f"iant_ga_report: --versus {v}: no such genome in {a.out} (there are {', '.join(runs)})")
    pairs = []
    for i, v in enumerate(versus):  # the --versus genomes among themselves, later against earlier
        pairs += [(w, v) for w in versus[i + 1:]]
    pairs += [(g, v) for g in runs if g not in versus for v in versus]
    for p in a.pair:
        x, sep, y = p.partition(":")
        if not sep or x not in runs or y not in runs:
            fail(f"iant_ga_report: --pair {p!r} is not X:Y of two genomes in {a.out}")
        pairs.append((x, y))

    print("| genome | layouts | collected per hour (mean ± 95% CI) | sd |")
    print("|---|---|---|---|")
    for g, r in runs.items():
        m, sd, ci = mean_ci([r[i] for i in sorted(r)])
        print(f"| {label(g, extra)} | {len(r)} | {m:.1f} ± {fmt(ci, '.1f')} | {fmt(sd, '.1f')} |")
    print()
    print("| genome | against | layouts | means | paired difference (95% CI) | in % of the second | paired t (dof), p |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for x, y in pairs:
        row = paired(runs[x], runs[y])
        rows.append({"genome": x, "against": y, **row})
        print(f"| {label(x, extra)} | {label(y, extra)} | {row['n']} | {fmt(row['mean_x'], '.1f')} vs "
              f"{fmt(row['mean_y'], '.1f')} | {fmt(row['difference'], '+.1f')} ± {fmt(row['ci95'], '.1f')} | "
              f"{fmt(row['percent'], '+.1f')}% [{fmt(row['percent_low'], '+.1f')}, {fmt(row['percent_high'], '+.1f')}] | "
              f"{fmt(row['t'], '.2f')} ({row['dof']}), {fmt(row['p'], '.3g')} |")

    if a.tables:
        os.makedirs(a.tables, exist_ok=True)
        layouts = sorted(set().union(*(set(r) for r in runs.values())))
        tmp = os.path.join(a.tables, ".layouts.csv.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["layout"] + list(runs))
            for i in layouts:
                w.writerow([i] + [repr(runs[g][i]) if i in runs[g] else "" for g in runs])
        os.replace(tmp, os.path.join(a.tables, "layouts.csv"))
        tmp = os.path.join(a.tables, ".paired.csv.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["genome", "against"], lineterminator="\n")
            w.writeheader()
            for row in rows:
                w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
        os.replace(tmp, os.path.join(a.tables, "paired.csv"))


if __name__ == "__main__":
    main(sys.argv[1:])
