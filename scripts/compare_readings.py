#!/usr/bin/env python3
"""The study's claims against formica's runs in each reading of positional error.

    compare_readings.py --run cells=DIR --run metres=DIR --run 8cm=DIR --out FOLDER

Each DIR is the `tables/` folder of a `formica experiment` run (or a copy of its
resources_vs_error.csv, swap.csv, parameters.csv and, where there is one,
swap_all.csv and generations.csv). Writes FOLDER/claims.md (one line per claim of
docs/study.md, the study's figure and formica's in each reading with a
verdict) and FOLDER/readings_*.png (the resources-vs-sigma curves on one figure
with the study's sigma in cm on the x axis, the swap bars of every reading beside
the study's five values, the parameter directions). Needs matplotlib.

The verdict rules are stated in claims.md itself (RULES below), so a reader can
check each verdict against the numbers beside it."""

import argparse
import csv
import math
import os

import scipy.stats

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CELL_M = 10.0 / 90.0  # the study's grid: 90 cells over 10 m

# How each reading turns a condition's sigma in cells of the 90-cell grid back into
# the study's quoted centimetres (worlds/README.md).
TO_CM = {
    "cells": lambda cells: cells,                 # the number as cells
    "metres": lambda cells: cells * CELL_M * 100,  # the number as cm
    "8cm": lambda cells: cells * 8.0,              # the number as cm of 8 cm cells
}

SYMBOL = {
    "informed_search_decay": "λ_id",
    "site_fidelity_rate": "λ_sf",
    "pheromone_laying_rate": "λ_lp",
    "pheromone_following_rate": "λ_fp",
}

# The study's swap figures (docs/study.md): world -> (pct, t).
STUDY_SWAP = [
    ("45 cm", {"sigma_cm": 45, "d_e": 0}, 2.0, 4.5),
    ("90 cm", {"sigma_cm": 90, "d_e": 0}, 2.5, 5.2),
    ("40% detection", {"sigma_cm": 0, "d_e": 0.4}, 11.0, 21.0),
    ("80% detection", {"sigma_cm": 0, "d_e": 0.8}, 29.0, 32.0),
    ("45 cm + 40%", {"sigma_cm": 45, "d_e": 0.4}, 1.1, 2.2),
]

# The study's parameter shifts, combined error against none (docs/study.md).
STUDY_COMBINED_SHIFT = {"site_fidelity_rate": -10, "pheromone_laying_rate": 40,
                        "pheromone_following_rate": 5, "informed_search_decay": 20}

RULES = """Verdict rules (the same for every reading):
- *swap*: **reproduced** when the study's percentage lies inside formica's 95% interval of the
  swap over all replicate pairs (or, where that was not run, within the study form's
  ±1.96·se) and formica's study-form test has the study's sign and p < 0.05; **partly** when
  the sign and significance agree but the size does not; **not reproduced** otherwise.
- *sweep shape*: positional — falls (σ = 100 cm below no error, two-sample interval apart) and
  flattens late (less than half of the fall from 0 to 100 cm has happened by 30 cm, and the last
  stretch, 75 → 100 cm, is less steep than the mean slope); detection — falls and steepens (the
  fall from 0.6 to 0.8 exceeds the fall from 0 to 0.2).
- *ratio* (combined vs none): reproduced when the study's 60% lies in formica's 95% interval of
  the ratio, partly when within 15 points, not reproduced otherwise.
- *parameter directions*: counted per parameter as agreeing when the mean moves the study's way;
  *reproduced* when all agree and at least one is significant (Welch p < 0.05 over replicates),
  partly when most agree, not reproduced otherwise.
- *convergence*: the generation by which the no-error population mean first comes within 5% of
  its mean over the last ten generations; reproduced at or before 60."""


def read(path):
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x not in ("", None) else float("nan")


def welch(m1, s1, n1, m2, s2, n2):
    """Welch's t of the second mean against the first, its Welch-Satterthwaite dof and two-sided
    p (SciPy's ttest_ind_from_stats); NaN where there is no spread."""
    v = s1 * s1 / n1 + s2 * s2 / n2
    if not v > 0:
        return float("nan"), float("nan"), float("nan")
    dof = v * v / ((s1 ** 4) / (n1 * n1 * (n1 - 1)) + (s2 ** 4) / (n2 * n2 * (n2 - 1)))
    r = scipy.stats.ttest_ind_from_stats(m2, s2, n2, m1, s1, n1, equal_var=False)
    return float(r.statistic), dof, float(r.pvalue)


class Run:
    """One reading's tables."""

    def __init__(self, reading, folder):
        self.reading = reading
        self.folder = folder
        self.res = read(os.path.join(folder, "resources_vs_error.csv")) or []
        self.swap = read(os.path.join(folder, "swap.csv")) or []
        self.swap_all = read(os.path.join(folder, "swap_all.csv"))
        self.params = read(os.path.join(folder, "parameters.csv")) or []
        self.gens = read(os.path.join(folder, "generations.csv"))
        self.by_cond = {}
        for r in self.res:
            cm = TO_CM[reading](num(r["positional_sigma_cells"]))
            self.by_cond[r["condition"]] = {"sigma_cm": round(cm, 6), "d_e": num(r["detection_miss_rate"]),
                                            "mean": num(r["mean"]), "sd": num(r["sd"]),
                                            "n": int(r["replicates"]), "ci95": num(r["ci95"])}

    def find(self, sigma_cm, d_e):
        for name, c in self.by_cond.items():
            if abs(c["sigma_cm"] - sigma_cm) < 0.5 and abs(c["d_e"] - d_e) < 1e-9:
                return name
        return None

    def param(self, cond, name):
        for r in self.params:
            if r["condition"] == cond and r["parameter"] == name:
                return num(r["mean"]), num(r["sd"])
        return float("nan"), float("nan")

    def swap_row(self, cond):
        return next((r for r in self.swap if r["world"] == cond), None)

    def swap_all_row(self, cond):
        if not self.swap_all:
            return None
        return next((r for r in self.swap_all if r["world"] == cond), None)


def fmt(x, d=1):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}"


def pfmt(p):
    if p is None or math.isnan(p):
        return "—"
    return f"{p:.2g}" if p >= 1e-4 else "<1e-4"


def swap_claim(run, where, study_pct):
    cond = run.find(where["sigma_cm"], where["d_e"])
    row = run.swap_row(cond) if cond else None
    if not row:
        return "not run", None
    pct, t, p = num(row["pct_difference"]), num(row["t"]), num(row["p"])
    allrow = run.swap_all_row(cond)
    if allrow:
        lo, hi = num(allrow["pct_ci95_low"]), num(allrow["pct_ci95_high"])
        allpct = num(allrow["pct_difference"])
        inside = lo <= study_pct <= hi
        text = (f"{pct:+.1f}% (t = {t:.1f}, p {pfmt(p)}); all pairs {allpct:+.1f}% "
                f"[{lo:+.1f}, {hi:+.1f}]")
    else:
        se = abs(pct / t) if t not in (0, float("nan")) and not math.isnan(t) and t != 0 else float("nan")
        inside = not math.isnan(se) and abs(pct - study_pct) <= 1.96 * se
        text = f"{pct:+.1f}% (t = {t:.1f}, p {pfmt(p)}); all pairs not run"
    same_sign_sig = (pct > 0) == (study_pct > 0) and p < 0.05
    verdict = "reproduced" if inside and same_sign_sig else "partly" if same_sign_sig else "not reproduced"
    return text, verdict


def sweep_positional(run):
    pts = sorted((c["sigma_cm"], c) for c in run.by_cond.values() if c["d_e"] == 0)
    if len(pts) < 3:
        return "not run", None
    zero = pts[0][1]
    last = pts[-1][1]
    fall = zero["mean"] - last["mean"]
    se = math.sqrt(zero["sd"] ** 2 / zero["n"] + last["sd"] ** 2 / last["n"])
    falls = fall > 1.96 * se
    by = {round(s): c["mean"] for s, c in pts}
    at30 = by.get(30, float("nan"))
    early = (zero["mean"] - at30) / fall if fall > 0 else float("nan")
    s75 = by.get(75, float("nan"))
    last_slope = (s75 - last["mean"]) / (pts[-1][0] - 75) if 75 in by else float("nan")
    mean_slope = fall / (pts[-1][0] - pts[0][0])
    late_flat = early < 0.5 and last_slope < mean_slope
    text = (f"{zero['mean']:.1f} → {last['mean']:.1f} at 100 cm (fall {fall:+.1f} ± {1.96 * se:.1f}); "
            f"{100 * early:.0f}% of the fall by 30 cm; slope 75→100 {last_slope:.2f}/cm vs mean {mean_slope:.2f}/cm")
    verdict = "reproduced" if falls and late_flat else "partly" if falls else "not reproduced"
    return text, verdict


def sweep_detection(run):
    pts = sorted((c["d_e"], c) for c in run.by_cond.values() if c["sigma_cm"] == 0)
    by = {round(d, 3): c["mean"] for d, c in pts}
    if not all(k in by for k in (0.0, 0.2, 0.6, 0.8)):
        return "not run", None
    first, lastfall = by[0.0] - by[0.2], by[0.6] - by[0.8]
    falls = by[0.8] < by[0.0]
    text = (f"{by[0.0]:.1f}, " + ", ".join(f"{by[k]:.1f}" for k in (0.2, 0.4, 0.6, 0.8) if k in by) +
            f"; fall 0→0.2 {first:.1f}, 0.6→0.8 {lastfall:.1f}")
    verdict = "reproduced" if falls and lastfall > first else "partly" if falls else "not reproduced"
    return text, verdict


def combined_ratio(run):
    none = run.find(0, 0)
    comb = run.find(45, 0.4)
    if not none or not comb:
        return "not run", None
    a, b = run.by_cond[none], run.by_cond[comb]
    r = b["mean"] / a["mean"]
    # delta method on the ratio of two independent means
    se = r * math.sqrt((a["sd"] / a["mean"]) ** 2 / a["n"] + (b["sd"] / b["mean"]) ** 2 / b["n"])
    lo, hi = 100 * (r - 1.96 * se), 100 * (r + 1.96 * se)
    verdict = "reproduced" if lo <= 60 <= hi else "partly" if abs(100 * r - 60) <= 15 else "not reproduced"
    return f"{100 * r:.0f}% [{lo:.0f}, {hi:.0f}]", verdict


def directions(run, cond_from, conds_to, expected):
    """expected: parameter -> +1 (rises) or -1 (falls). Returns text, verdict."""
    if not cond_from or not all(conds_to):
        return "not run", None
    parts, agree, total, sig = [], 0, 0, False
    for name, sign in expected.items():
        m0, s0 = run.param(cond_from, name)
        n0 = run.by_cond[cond_from]["n"]
        cells = []
        for c in conds_to:
            m1, s1 = run.param(c, name)
            n1 = run.by_cond[c]["n"]
            t, dof, p = welch(m0, s0, n0, m1, s1, n1)
            ok = (m1 - m0) * sign > 0
            agree += ok
            total += 1
            sig = sig or (ok and p < 0.05)
            cells.append(f"{m1:.2f} (p {pfmt(p)})")
        parts.append(f"{SYMBOL[name]} {m0:.2f} → " + ", ".join(cells))
    verdict = ("reproduced" if agree == total and sig else "partly" if agree * 2 > total else "not reproduced")
    return "; ".join(parts) + f" — {agree}/{total} the study's way", verdict


def combined_shift(run):
    none, comb = run.find(0, 0), run.find(45, 0.4)
    if not none or not comb:
        return "not run", None
    parts, agree, sig = [], 0, False
    for name, pct in STUDY_COMBINED_SHIFT.items():
        m0, s0 = run.param(none, name)
        m1, s1 = run.param(comb, name)
        t, dof, p = welch(m0, s0, run.by_cond[none]["n"], m1, s1, run.by_cond[comb]["n"])
        ours = 100 * (m1 - m0) / m0 if m0 else float("nan")
        ok = (ours > 0) == (pct > 0)
        agree += ok
        sig = sig or (ok and p < 0.05)
        parts.append(f"{SYMBOL[name]} {ours:+.0f}% (p {pfmt(p)})")
    verdict = "reproduced" if agree == 4 and sig else "partly" if agree >= 3 else "not reproduced"
    return ", ".join(parts) + f" — {agree}/4 the study's way", verdict


def convergence(run):
    if not run.gens:
        return "generations not kept", None
    rows = [r for r in run.gens if r["condition"] == run.find(0, 0)]
    if not rows:
        return "not run", None
    y = [num(r["mean_per_eval"]) for r in rows]
    final = sum(y[-10:]) / len(y[-10:])
    gen = next((int(r["generation"]) for r, v in zip(rows, y) if v >= 0.95 * final), None)
    verdict = "reproduced" if gen is not None and gen <= 60 else "not reproduced"
    return f"population mean within 5% of its final {final:.1f} by generation {gen}", verdict


def curves_figure(runs, path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, run in enumerate(runs):
        pts = sorted((c["sigma_cm"], c["mean"], c["ci95"]) for c in run.by_cond.values() if c["d_e"] == 0)
        if not pts:
            continue
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[0 if math.isnan(p[2]) else p[2] for p in pts],
                    marker="o", capsize=3, label=f"{run.reading} reading", color=f"C{k}")
    ax.set_xlabel("positional error σ as the study quotes it (cm)")
    ax.set_ylabel("resources collected per evaluation\n(final mean genomes, 95% interval)")
    ax.set_title("Resources vs positional error, each reading of σ")
    ax.set_ylim(bottom=0)
    ax.legend()
    save(fig, path)


def swap_figure(runs, path):
    fig, ax = plt.subplots(figsize=(8, 4.2))
    labels = [s[0] for s in STUDY_SWAP]
    width = 0.8 / (len(runs) + 1)
    xs = range(len(labels))
    ax.bar([x - 0.4 + width / 2 for x in xs], [s[2] for s in STUDY_SWAP], width, label="the study", color="k")
    for k, run in enumerate(runs):
        vals, lo, hi = [], [], []
        for _, where, _, _ in STUDY_SWAP:
            cond = run.find(where["sigma_cm"], where["d_e"])
            allrow = run.swap_all_row(cond) if cond else None
            row = run.swap_row(cond) if cond else None
            if allrow:
                v = num(allrow["pct_difference"])
                vals.append(v)
                lo.append(v - num(allrow["pct_ci95_low"]))
                hi.append(num(allrow["pct_ci95_high"]) - v)
            else:
                vals.append(num(row["pct_difference"]) if row else float("nan"))
                lo.append(0)
                hi.append(0)
        ax.bar([x - 0.4 + width * (k + 1.5) for x in xs], vals, width, yerr=[lo, hi], capsize=2,
               label=f"{run.reading} reading", color=f"C{k}")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xticks(list(xs))
    ax.set_xticklabels(labels)
    ax.set_ylabel("swap gain of the adapted genome (%)")
    ax.set_title("Parameter swap: the study's five values and each reading\n"
                 "(bars with intervals: all replicate pairs; without: the study's one-genome form)")
    ax.legend(fontsize=8)
    save(fig, path)


def params_figure(runs, path):
    names = list(SYMBOL)
    fig, axes = plt.subplots(1, len(names), figsize=(15, 3.6))
    for k, run in enumerate(runs):
        for ax, name in zip(axes, names):
            conds = [run.find(0, 0), run.find(45, 0), run.find(90, 0), run.find(0, 0.4), run.find(0, 0.8),
                     run.find(45, 0.4)]
            ys = [run.param(c, name)[0] if c else float("nan") for c in conds]
            ax.plot(range(len(conds)), ys, marker="o", label=run.reading, color=f"C{k}")
            ax.set_xticks(range(len(conds)))
            ax.set_xticklabels(["none", "45cm", "90cm", "40%", "80%", "45+40"], fontsize=8)
            ax.set_title(SYMBOL[name] + " (" + name + ")", fontsize=9)
    axes[0].legend(fontsize=8)
    save(fig, path)


def save(fig, path):
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", action="append", required=True, help="READING=DIR, READING one of " + ", ".join(TO_CM))
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    runs = []
    for spec in a.run:
        reading, _, folder = spec.partition("=")
        if reading not in TO_CM or not folder:
            ap.error(f"--run {spec}: READING=DIR with READING one of {', '.join(TO_CM)}")
        runs.append(Run(reading, folder))
    os.makedirs(a.out, exist_ok=True)

    claims = [("convergence", "fitness and the four key parameters stabilise after about 50 generations (formica: fitness only)",
               convergence),
              ("combined vs none", "converged fitness about 60% of the error-free", combined_ratio),
              ("combined vs none, parameters", "λ_sf −10%, λ_lp +40%, λ_fp +5%, λ_id +20%", combined_shift),
              ("positional sweep 0–100 cm", "falls with error; flattens as σ approaches 100 cm", sweep_positional),
              ("positional error, parameters (0, 45, 90 cm)", "λ_id higher; site fidelity F(c) lower (λ_sf lower)",
               lambda r: directions(r, r.find(0, 0), [r.find(45, 0), r.find(90, 0)],
                                    {"informed_search_decay": +1, "site_fidelity_rate": -1})),
              ("detection sweep", "falls, the slope steepening as the error grows", sweep_detection),
              ("detection error, parameters (0, 40, 80%)", "λ_id lower; pheromone laying F(c) higher (λ_lp higher)",
               lambda r: directions(r, r.find(0, 0), [r.find(0, 0.4), r.find(0, 0.8)],
                                    {"informed_search_decay": -1, "pheromone_laying_rate": +1}))]
    for label, where, pct, t in STUDY_SWAP:
        claims.append((f"swap, {label}", f"{pct:+.1f}%, t(198) = {t}",
                       (lambda w, p: lambda r: swap_claim(r, w, p))(where, pct)))

    lines = ["| claim | the study | " + " | ".join(f"{r.reading} reading" for r in runs) + " |",
             "|---|---|" + "---|" * len(runs)]
    tally = {r.reading: {} for r in runs}
    for name, study, fn in claims:
        cells = []
        for r in runs:
            text, verdict = fn(r)
            key = verdict or "not run"
            tally[r.reading][key] = tally[r.reading].get(key, 0) + 1
            cells.append(f"{text} — **{verdict}**" if verdict else text)
        lines.append(f"| {name} | {study} | " + " | ".join(cells) + " |")
    lines.append("")
    for r in runs:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(tally[r.reading].items()))
        lines.append(f"- {r.reading} reading ({r.folder}): {counts}")
    lines += ["", RULES, ""]
    with open(os.path.join(a.out, "claims.md.tmp"), "w") as f:
        f.write("\n".join(lines))
    os.replace(os.path.join(a.out, "claims.md.tmp"), os.path.join(a.out, "claims.md"))
    curves_figure(runs, os.path.join(a.out, "readings_resources_vs_sigma.png"))
    swap_figure(runs, os.path.join(a.out, "readings_swap.png"))
    params_figure(runs, os.path.join(a.out, "readings_parameters.png"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
