#!/usr/bin/env python3
"""Why the same error sizes cost differently in the grid and the iAnt world (issue 37, item 3).

Usage: error_structure.py OUT [--formica BIN] [--params FILE] [--seed N] [--replicates N]
                              [--iant-replicates N] [--threads N] [--bias SCALE_SD,HEADING_DEG]

Evaluates one genome (default worlds/params/paper-evolved.yaml) on the same layouts (seed N,
replicates 0..) in:
- worlds/iant-grid.yaml without error;
- worlds/iant-grid-measured.yaml: the lab's measured lines, every error drawn afresh;
- worlds/iant-grid.yaml with each robot's constant bias alone (errors.robot_bias, --bias:
  default 0.12 and 6.9 degrees, the least-squares line through the origin of the lab's
  per-axis localisation sd at 2-5 m, 0.12 d);
- the same bias with the lab's travel line drawn afresh on top (errors.travel);
- worlds/iant.yaml as shipped, on the first --iant-replicates layouts (default 20; 0 skips it).
Writes OUT/<row>/ (evaluate's folders) and OUT/error-structure.csv: per row the completed
evaluations, the mean collected per hour with its 95% t-interval, the paired difference from
the error-free grid on the same layouts in % (with its 95% interval), and per 1 m bin at 1-2
to 4-5 m the localisation sd (x, y), the return and recruit rms and their event counts
(the pooled profiles of evaluate's emergent errors). Prints the table as markdown.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from iant_swap_report import mean_ci  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAB_TRAVEL = ["errors.travel.slope=[0.045, 0.173]", "errors.travel.intercept_m=[0.0932, -0.139]"]
BINS = [1, 2, 3, 4]  # 1-2 m .. 4-5 m



def fail(message):
    """Bad input: the message on stderr and exit code 2."""
    print(message, file=sys.stderr)
    sys.exit(2)

def rows(bias):
    scale, heading = bias
    b = [f"errors.robot_bias.scale_sd={scale}", f"errors.robot_bias.heading_sd_deg={heading}"]
    return [
        ("grid-none", "iant-grid.yaml", [], "iAnt grid, no error"),
        ("grid-measured", "iant-grid-measured.yaml", [], "iAnt grid, the lab's lines drawn afresh"),
        ("grid-bias", "iant-grid.yaml", b, f"iAnt grid, each robot's constant bias ({scale}, {heading} deg)"),
        ("grid-bias-travel", "iant-grid.yaml", b + LAB_TRAVEL, "the same bias, and the lab's travel line afresh"),
        ("iant", "iant.yaml", [], "worlds/iant.yaml as shipped"),
    ]


def evaluate(a, name, world, sets, replicates, out):
    folder = os.path.join(out, name)
    cmd = [a.formica, "evaluate", "--world", os.path.join(HERE, "worlds", world), "--params", a.params,
           "--replicates", str(replicates), "--seed", str(a.seed), "--threads", str(a.threads),
           "--format", "json", "--out", folder]
    for s in sets:
        cmd += ["--set", s]
    print(f"{name}: {' '.join(cmd)}", file=sys.stderr, flush=True)
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        print(f"error_structure: {name}: formica evaluate failed ({res.returncode}):\n{res.stderr}", file=sys.stderr)
        sys.exit(res.returncode)  # formica's own code: 2 for bad input, 1 for a failed run
    summary = json.loads(res.stdout)
    collected = {}
    with open(os.path.join(folder, "evaluations.csv")) as f:
        for r in csv.DictReader(f):
            if r["ok"] == "1":
                collected[int(r["replicate"])] = float(r["collected"])
    return summary["emergent"], collected


def cell(v, scale=1.0):
    return "" if v is None or (isinstance(v, float) and not math.isfinite(v)) else repr(v * scale)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--formica", default=os.path.join(HERE, "build", "bin", "formica"))
    ap.add_argument("--params", default=os.path.join(HERE, "worlds", "params", "paper-evolved.yaml"))
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--replicates", type=int, default=100)
    ap.add_argument("--iant-replicates", type=int, default=20)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--bias", default="0.12,6.9")
    a = ap.parse_args(argv)
    try:
        bias = tuple(float(v) for v in a.bias.split(","))
        assert len(bias) == 2
    except (ValueError, AssertionError):
        fail(f"error_structure: --bias {a.bias!r} is not SCALE_SD,HEADING_DEG")
    if a.replicates < 2 or a.iant_replicates < 0 or a.iant_replicates > a.replicates:
        fail("error_structure: --replicates must be at least 2 and --iant-replicates in [0, --replicates]")
    os.makedirs(a.out, exist_ok=True)
    table = []
    base = None
    for name, world, sets, label in rows(bias):
        n = a.iant_replicates if name == "iant" else a.replicates
        if n == 0:
            continue
        emergent, collected = evaluate(a, name, world, sets, n, a.out)
        if base is None:
            base = collected
        xs = [collected[i] for i in sorted(collected)]
        m, _, ci = mean_ci(xs)
        both = sorted(set(collected) & set(base))
        mb = sum(base[i] for i in both) / len(both)
        d, _, dci = mean_ci([collected[i] - base[i] for i in both])
        row = {"row": name, "what": label, "world": world, "sets": " ".join(sets), "n": len(xs), "collected": m,
               "ci95": ci, "vs_none_percent": 100 * d / mb, "vs_none_low": 100 * (d - dci) / mb,
               "vs_none_high": 100 * (d + dci) / mb}
        for k in BINS:
            loc = emergent["localisation_error"][k]
            row[f"loc_sd_x_{k}m"], row[f"loc_sd_y_{k}m"] = loc["sd_x_m"], loc["sd_y_m"]
            for kind in ("return", "recruit"):
                b = emergent[f"{kind}_error"][k]
                row[f"{kind}_rms_{k}m"], row[f"{kind}_n_{k}m"] = b["rms_m"], b["n"]
        table.append(row)
    tmp = os.path.join(a.out, ".error-structure.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]), lineterminator="\n")
        w.writeheader()
        for r in table:
            w.writerow({k: (cell(v) if isinstance(v, float) or v is None else v) for k, v in r.items()})
    os.replace(tmp, os.path.join(a.out, "error-structure.csv"))

    def cm(v):
        return "—" if v is None else f"{100 * v:.0f}"
    print("| world | n | collected per hour | vs no error (paired, 95% CI) | localisation sd x / y, 2–3 / 4–5 m (cm) "
          "| return rms, 2–3 / 3–4 / 4–5 m (cm) | recruit rms, 2–3 / 3–4 / 4–5 m (cm) |")
    print("|---|---|---|---|---|---|---|")
    for r in table:
        vs = "—" if r["row"] == "grid-none" else f"{r['vs_none_percent']:+.1f}% [{r['vs_none_low']:+.1f}, {r['vs_none_high']:+.1f}]"
        print(f"| {r['what']} | {r['n']} | {r['collected']:.1f} ± {r['ci95']:.1f} | {vs} | "
              f"{cm(r['loc_sd_x_2m'])} / {cm(r['loc_sd_y_2m'])}, {cm(r['loc_sd_x_4m'])} / {cm(r['loc_sd_y_4m'])} | "
              f"{cm(r['return_rms_2m'])} / {cm(r['return_rms_3m'])} / {cm(r['return_rms_4m'])} | "
              f"{cm(r['recruit_rms_2m'])} / {cm(r['recruit_rms_3m'])} / {cm(r['recruit_rms_4m'])} |")


if __name__ == "__main__":
    main(sys.argv[1:])
