#!/usr/bin/env python3
"""Tests of scripts/compare_readings.py's statistics: Welch's t of the second mean against the
first, its Welch-Satterthwaite degrees of freedom and two-sided p, against values the script's
earlier hand-written t-distribution gave (agreeing with SciPy's to 1e-12 in p)."""
import importlib.util
import math
import os
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = importlib.util.spec_from_file_location(
    "compare_readings", os.path.join(HERE, "..", "..", "scripts", "compare_readings.py"))
readings = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(readings)


class Welch(unittest.TestCase):
    # (m1, s1, n1, m2, s2, n2) -> (t, dof, p); p to 1e-9 (the continued fraction's accuracy).
    CASES = [
        ((160.2, 12.1, 10, 171.4, 9.8, 10), (2.274609917855792, 17.255233118943615, 0.03596523534180789)),
        ((100, 5, 30, 98, 7, 50), (-1.4852213144650115, 75.50981910325896, 0.14164826540841335)),
        ((50, 1, 3, 55, 2, 4), (4.330127018922194, 4.571428571428572, 0.00918278474726228)),
    ]

    def test_against_recorded_values(self):
        for args, (t, dof, p) in self.CASES:
            got = readings.welch(*args)
            self.assertAlmostEqual(got[0], t, delta=1e-12)
            self.assertAlmostEqual(got[1], dof, delta=1e-9)
            self.assertAlmostEqual(got[2], p, delta=1e-9)

    def test_no_spread_is_no_test(self):
        self.assertTrue(all(math.isnan(v) for v in readings.welch(1, 0, 5, 2, 0, 5)))


if __name__ == "__main__":
    unittest.main()
