#!/usr/bin/env python3
"""Tests of scripts/plot_profiles.py: its 95% interval of an sd (the Wilson-Hilferty chi-square
quantiles) against SciPy's exact chi-square quantiles, and the figure drawn from an evaluate
JSON and from a compare emergent.json picked by PARAMS/WORLD, a missing pick refused naming
what there is."""
import importlib.util
import json
import math
import os
import tempfile
import unittest

import scipy.stats

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = importlib.util.spec_from_file_location(
    "plot_profiles", os.path.join(HERE, "..", "..", "scripts", "plot_profiles.py"))
profiles = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(profiles)

BINS = [{"from_m": 0.0, "to_m": 1.0, "n": 12.0, "sd_x_m": 0.05, "sd_y_m": 0.07},
        {"from_m": 1.0, "to_m": 2.0, "n": 40.0, "sd_x_m": 0.12, "sd_y_m": None},
        {"from_m": 2.0, "to_m": 3.0, "n": 2.0, "sd_x_m": 0.3, "sd_y_m": 0.3}]
EMERGENT = {"localisation_error": BINS, "travel_error": BINS}


class Interval(unittest.TestCase):
    def test_close_to_the_exact_chi_square_interval(self):
        # Wilson-Hilferty is within 0.5% of the exact bounds from 10 events on; the figure's
        # bars need no more.
        for n in (10, 30, 100, 1000):
            lo, hi = profiles.interval(1.0, n)
            k = n - 1
            exact_lo = math.sqrt(k / scipy.stats.chi2.ppf(0.975, k))
            exact_hi = math.sqrt(k / scipy.stats.chi2.ppf(0.025, k))
            self.assertAlmostEqual(lo / exact_lo, 1, delta=0.005, msg=n)
            self.assertAlmostEqual(hi / exact_hi, 1, delta=0.005, msg=n)
            self.assertLess(lo, 1.0)
            self.assertGreater(hi, 1.0)


class Figure(unittest.TestCase):
    def is_png(self, path):
        with open(path, "rb") as f:
            return f.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 10000

    def test_from_evaluate_and_from_compare(self):
        with tempfile.TemporaryDirectory() as d:
            ev = os.path.join(d, "run.json")
            json.dump({"emergent": EMERGENT}, open(ev, "w"))
            profiles.main(ev, os.path.join(d, "a.png"), "a title")
            self.assertTrue(self.is_png(os.path.join(d, "a.png")))
            cmp = os.path.join(d, "emergent.json")
            json.dump({"mean": {"iant": EMERGENT}}, open(cmp, "w"))
            profiles.main(cmp + "#mean/iant", os.path.join(d, "b.png"))
            self.assertTrue(self.is_png(os.path.join(d, "b.png")))
            with self.assertRaises(SystemExit) as e:
                profiles.main(cmp + "#best/iant", os.path.join(d, "c.png"))
            self.assertIn("no 'best/iant' (has: mean/iant)", str(e.exception))
            self.assertFalse(os.path.exists(os.path.join(d, "c.png")))


if __name__ == "__main__":
    unittest.main()
