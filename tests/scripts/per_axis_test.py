#!/usr/bin/env python3
"""Tests of scripts/per_axis.py: each axis against the lab's line with its mark, the return
and recruit rows, the CSV it writes, and exit 2 on a file that is no evaluate JSON."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "per_axis.py")


def bins(sd, rms=None):
    return [{"from_m": float(lo), "to_m": float(lo + 1), "n": 50.0, "sd_x_m": sd, "sd_y_m": 2 * sd, "rms_m": rms}
            for lo in range(8)]


class PerAxis(unittest.TestCase):
    def test_rows_marks_and_csv(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "e.json")
            with open(path, "w") as f:
                json.dump({"emergent": {"localisation_error": bins(0.2), "travel_error": bins(0.3),
                                        "return_error": bins(0.1, 0.25), "recruit_error": bins(0.1, 0.75)}}, f)
            out = os.path.join(d, "t.csv")
            r = subprocess.run([sys.executable, SCRIPT, path, "--csv", out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            # Localisation y at 2.5 m: 40 cm against the lab's 0.166 * 250 - 16.1 = 25.4 cm, +57%.
            self.assertIn("| localisation | y | 2–3 m | 40.0 | 25.4 | +57% | 50 | yes |", r.stdout)
            # Travel x at 5.5 m: 30 cm against 0.045 * 550 + 9.32 = 34.1 cm, -12%; never fitted.
            self.assertIn("| travel | x | 5–6 m | 30.0 | 34.1 | -12% | 50 | no: out of sample |", r.stdout)
            self.assertIn("| return error rms, cm (events) | 25.0 (50) |", r.stdout)
            self.assertIn("| recruit error rms, cm (events) | 75.0 (50) |", r.stdout)
            rows = list(csv.DictReader(open(out)))
            self.assertEqual(len(rows), 20 + 10)
            self.assertEqual(sum(int(x["fitted"]) for x in rows), 6)  # localisation x and y at 2-5 m

    def test_a_file_that_is_no_evaluate_json_exits_2(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "e.json")
            with open(path, "w") as f:
                f.write("[1, 2]")
            r = subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2)
            self.assertIn("not the JSON of formica evaluate", r.stderr)


if __name__ == "__main__":
    unittest.main()
