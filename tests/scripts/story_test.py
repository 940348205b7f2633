#!/usr/bin/env python3
"""Tests of scripts/story.py, the main job's summary page: the lab's lines and tolerances,
the gap's words following the difference's sign and Welch interval, and refusals (exit 2,
nothing written) of a folder that is not a compare output or has no iAnt world."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "story.py")


def bins(sd_x_m, sd_y_m):
    return [{"from_m": float(lo), "to_m": float(lo + 1), "n": 100.0, "sd_x_m": sd_x_m, "sd_y_m": sd_y_m} for lo in range(8)]


def write_compare(folder, difference, half_width, tag=0.55, loc=(0.335, 0.20)):
    """A compare folder (iant-physics first, then iant, 8 layouts each) and beside it a grid
    evaluate folder of 100 layouts collecting 180 +- 5, so that iant's mean lies
    `difference` from the grid's; `half_width` is the paired interval's half-width."""
    grid = os.path.join(folder, "grid")
    os.makedirs(grid)
    with open(os.path.join(grid, "evaluations.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["replicate", "ok", "collected"])
        for i in range(100):
            w.writerow([i, 1, 180 + (3 if i % 2 else -3)])  # mean 180, sd about 3
    iant = [180 + difference + (k - 3.5) for k in range(8)]
    physics = [190 + (k - 3.5) for k in range(8)]
    with open(os.path.join(folder, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["params", "world", "replicate", "ok", "collected"])
        for k in range(8):
            w.writerow(["mean", "iant-physics", k, 1, physics[k]])
            w.writerow(["mean", "iant", k, 1, iant[k]])
    summary = [
        {"params": "mean", "world": "iant-physics", "engine": "physics", "n": 8, "mean": 190.0, "ci95": 2.0},
        {"params": "mean", "world": "iant", "engine": "physics", "n": 8, "mean": 180.0 + difference, "ci95": 2.0},
    ]
    with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(summary[0]))
        w.writeheader()
        w.writerows(summary)
    paired = [{"params": "mean", "world": "iant", "reference": "iant-physics", "n": 8, "mean_difference": difference - 10,
               "ci95": half_width, "t": -2.5, "p": 0.04}]
    with open(os.path.join(folder, "paired.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(paired[0]))
        w.writeheader()
        w.writerows(paired)
    emergent = {"mean": {"iant": {"tag_detection_probability": tag, "neighbour_detection_probability": 0.43,
                                  "localisation_error": bins(*loc), "travel_error": bins(0.30, 0.30)}}}
    with open(os.path.join(folder, "emergent.json"), "w") as f:
        json.dump(emergent, f)
    return grid


def read(path):
    with open(path) as f:
        return f.read()


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class Story(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.folder = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def test_a_gap_of_the_labs_sign_is_said_and_the_figures_scored(self):
        grid = write_compare(self.folder, -12.0, 5.0)
        out = os.path.join(self.folder, "summary.md")
        r = run(self.folder, grid, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        text = read(out)
        self.assertIn("collects 12.0 less per hour than in the error-free grid (7% less; the interval excludes no difference)", text)
        self.assertIn("the iAnt world collects -22.0 ± 5.0 per hour against the clean robot (`iant-physics`", text)
        self.assertIn("a gap of the lab's sign", text)
        # The lab's localisation x line at 2.5 m is 0.164 * 250 - 15.3 = 25.7 cm: 33.5 cm is
        # +30% (within 35%); y at 20 cm against 25.4 cm is -21% (within); at 3.5 m x's 42.1
        # cm holds 33.5 (-20%), at 4.5 m 58.5 cm does not (-43%).
        self.assertIn("| localisation sd x, 2–3 m (n 100) | 33.5 cm | 25.7 cm | ± 35% | yes |", text)
        self.assertIn("| localisation sd x, 4–5 m (n 100) | 33.5 cm | 58.5 cm | ± 35% | **no** |", text)
        self.assertIn("| tag detection probability | 0.550 | 0.55 | ± 0.08 | yes |", text)
        # Travel at 2.5 m: the lab's rms of (20.57, 29.35) cm is 25.3 cm; 30 cm is +18%.
        self.assertIn("| travel rms of the axes' sd, 2–3 m (n 100) | 30.0 cm | 25.3 cm | ± 35% | yes |", text)
        figures = [line for line in text.splitlines() if line.startswith("| ") and ("sd" in line or "probability" in line)]
        self.assertEqual(len(figures), 11)
        within = sum(1 for line in figures if line.endswith("| yes |"))
        self.assertIn(f"**The errors.** {within} of the 11 figures", text)
        # Each axis, the bins the check leaves out marked: travel y at 4.5 m against the lab's
        # 0.173 * 450 - 13.9 = 63.9 cm is 30 cm, -53%; x at 1.5 m against 0.045 * 150 + 9.32 =
        # 16.1 cm is +87%; localisation x at 2.5 m is the check's own figure.
        self.assertIn("| travel | y | 4–5 m | 30.0 | 63.9 | -53% | 100 | no: out of sample |", text)
        self.assertIn("| travel | x | 1–2 m | 30.0 | 16.1 | +87% | 100 | no: out of sample |", text)
        self.assertIn("| localisation | x | 2–3 m | 33.5 | 25.7 | +30% | 100 | yes |", text)
        axes = [line for line in text.splitlines() if line.startswith("| localisation |") or line.startswith("| travel |")]
        self.assertEqual(len(axes), 20)
        self.assertEqual([f for f in os.listdir(self.folder) if ".tmp." in f], [])

    def test_an_interval_holding_zero_is_not_called_a_gap(self):
        # 8 values spread +-3.5 about 180 - 1 against 100 about 180: Welch's interval holds 0.
        grid = write_compare(self.folder, -1.0, 5.0)
        out = os.path.join(self.folder, "summary.md")
        self.assertEqual(run(self.folder, grid, out).returncode, 0)
        text = read(out)
        self.assertIn("these layouts do not settle the sign", text)
        self.assertIn("these layouts show no gap of that kind.", text)
        self.assertNotIn("opposite sign", text)

    def test_a_gap_of_the_other_sign_is_said(self):
        grid = write_compare(self.folder, +15.0, 5.0)
        out = os.path.join(self.folder, "summary.md")
        self.assertEqual(run(self.folder, grid, out).returncode, 0)
        self.assertIn("the opposite sign to the lab's", read(out))

    def test_bad_folders_are_refused_writing_nothing(self):
        out = os.path.join(self.folder, "summary.md")
        r = run(self.folder, self.folder, out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a formica compare output", r.stderr)
        self.assertFalse(os.path.exists(out))
        grid = write_compare(self.folder, -12.0, 5.0)
        r = run(self.folder, self.folder, out)  # no evaluations.csv there
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a formica evaluate output", r.stderr)
        self.assertFalse(os.path.exists(out))
        with open(os.path.join(self.folder, "summary.csv")) as f:
            text = f.read().replace(",iant,", ",other,")
        with open(os.path.join(self.folder, "summary.csv"), "w") as f:
            f.write(text)
        r = run(self.folder, grid, out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no world named iant", r.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual(run(self.folder, grid).returncode, 2)  # usage


if __name__ == "__main__":
    unittest.main()
