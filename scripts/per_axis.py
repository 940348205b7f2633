#!/usr/bin/env python3
"""Each axis of a physics world's error profiles against the lab's lines (issue 37, item 1).

Usage: per_axis.py EVALUATE.json [--csv OUT.csv]

EVALUATE.json is `formica evaluate --format json`'s output on a physics world. Prints, per
1 m bin from 1-2 to 5-6 m, the localisation and travel sd of each axis beside the lab's x and
y lines at the bin's middle (docs/iant-robot.md), the difference in %, the events, and whether
the world's fit chased that figure (the check of scripts/story.py: localisation per axis at
2-5 m; travel only as the rms of its axes) or it is out of sample; and, for the same bins, the
return and recruit errors (rms of the error's length; no lab figure). With --csv, the rows.
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from story import per_axis  # noqa: E402



def fail(message):
    """Bad input: the message on stderr and exit code 2."""
    print(message, file=sys.stderr)
    sys.exit(2)

def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("evaluate_json")
    ap.add_argument("--csv")
    a = ap.parse_args(argv)
    try:
        with open(a.evaluate_json) as f:
            e = json.load(f)["emergent"]
        e["localisation_error"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        fail(f"per_axis: {a.evaluate_json}: not the JSON of formica evaluate on a physics world ({err!r})")
    rows = per_axis(e)
    print("| error | axis | bin | measured (cm) | the lab (cm) | off | events | fitted |")
    print("|---|---|---|---|---|---|---|---|")
    for name, lo, axis, v, lab, n, scored in rows:
        off = "–" if v is None or lab <= 0 else f"{100 * (v / lab - 1):+.0f}%"
        print(f"| {name} | {axis} | {lo}–{lo + 1} m | {'–' if v is None else f'{v:.1f}'} | {lab:.1f} | {off} | {n} | "
              f"{'yes' if scored else 'no: out of sample'} |")
    print()
    print("| error | " + " | ".join(f"{lo}–{lo + 1} m" for lo in range(1, 6)) + " |")
    print("|---|" + "---|" * 5)
    for kind in ("return_error", "recruit_error"):
        bins = {int(b["from_m"]): b for b in e.get(kind, [])}
        cells = [("–" if bins.get(lo, {}).get("rms_m") is None else f"{100 * bins[lo]['rms_m']:.1f}") +
                 f" ({int(bins.get(lo, {}).get('n', 0))})" for lo in range(1, 6)]
        print(f"| {kind.replace('_', ' ')} rms, cm (events) | " + " | ".join(cells) + " |")
    if a.csv:
        tmp = a.csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["error", "from_m", "axis_or_rms", "measured_cm", "lab_cm", "events", "fitted"])
            for name, lo, axis, v, lab, n, scored in rows:
                w.writerow([name, lo, axis, "" if v is None else repr(v), repr(lab), n, int(scored)])
            for kind in ("return_error", "recruit_error"):
                for b in e.get(kind, []):
                    if 1 <= int(b["from_m"]) <= 5:
                        w.writerow([kind.replace("_error", ""), int(b["from_m"]), "rms",
                                    "" if b.get("rms_m") is None else repr(100 * b["rms_m"]), "", int(b["n"]), 0])
        os.replace(tmp, a.csv)


if __name__ == "__main__":
    main(sys.argv[1:])
