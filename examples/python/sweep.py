"""A parameter sweep in a notebook's style: the study's evolved CPFA genome in the paper's grid
as the detection miss rate grows, 30 layouts per point, plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep.py [--quick] [--out sweep.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import formica  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="5 layouts per point (for CI)")
ap.add_argument("--out", default="sweep.png")
args = ap.parse_args()

replicates = 5 if args.quick else 30
rates = np.linspace(0, 0.8, 9)
means, halfwidths = [], []
for d in rates:
    r = formica.evaluate("paper-grid", "paper-evolved", replicates=replicates, seed=1,
                         set={"errors.detection_miss_rate": float(d)})
    c = r.collected[r.ok]
    means.append(c.mean())
    halfwidths.append(1.96 * c.std(ddof=1) / np.sqrt(len(c)))
    print("detection miss rate %.1f: %.1f collected per hour (n = %d)" % (d, means[-1], len(c)))

plt.errorbar(rates, means, yerr=halfwidths, marker="o", capsize=3)
plt.xlabel("detection miss rate")
plt.ylabel("resources collected per hour")
plt.title("paper-evolved CPFA, paper grid (%d layouts per point)" % replicates)
plt.savefig(args.out, dpi=100, bbox_inches="tight")
print("figure in", args.out)
