#!/usr/bin/env python3
"""Paired comparison of `formica evaluate` runs made with the same --seed.

    examples/ddsa/paired.py NAME=DIR [NAME=DIR ...]

Each DIR holds an evaluations.csv. Replicate i of every run must have the same
layout seed (the same --seed gives the same layouts; checked here). Prints, per run,
the mean resources collected per evaluation with its 95% t interval, and for every
later run its paired difference against the first (mean, 95% t interval).
Standard library only."""
import csv
import math
import sys


def t_quantile(p, df):
    """Student t quantile by bisection on the CDF (Simpson integration of the density)."""
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)

    def cdf(x):
        n = 2000
        h = x / n
        f = lambda t: c * (1 + t * t / df) ** (-(df + 1) / 2)
        s = f(0) + f(x) + sum((4 if k % 2 else 2) * f(k * h) for k in range(1, n))
        return 0.5 + s * h / 3

    lo, hi = 0.0, 50.0
    for _ in range(80):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if cdf(mid) < p else (lo, mid)
    return (lo + hi) / 2


def summary(xs):
    n = len(xs)
    m = sum(xs) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, sd, t_quantile(0.975, n - 1) * sd / math.sqrt(n), n


def read(path):
    with open(path + "/evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    return {int(r["replicate"]): (r["layout_seed"], r["ok"], float(r["collected"])) for r in rows}


runs = [a.split("=", 1) for a in sys.argv[1:]]
data = [(name, read(d)) for name, d in runs]
first_name, first = data[0]
for name, d in data[1:]:
    assert d.keys() == first.keys(), f"{name}: other replicates than {first_name}"
    for i in d:
        assert d[i][0] == first[i][0], f"{name}: replicate {i} has another layout seed than {first_name}"
for name, d in data:
    assert all(v[1] == "1" for v in d.values()), f"{name}: failed evaluations"
    m, sd, h, n = summary([d[i][2] for i in sorted(d)])
    print(f"{name:>12}: mean {m:7.2f}  95% CI [{m - h:7.2f}, {m + h:7.2f}]  sd {sd:6.2f}  n {n}")
for name, d in data[1:]:
    diff = [first[i][2] - d[i][2] for i in sorted(d)]
    m, sd, h, n = summary(diff)
    print(f"{first_name} - {name}: mean {m:+7.2f}  95% CI [{m - h:+7.2f}, {m + h:+7.2f}]  sd {sd:6.2f}  (paired, n {n})")
print("layout seeds identical across runs: yes")
