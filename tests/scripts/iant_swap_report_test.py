#!/usr/bin/env python3
"""Tests of scripts/iant_swap_report.py: its statistics (SciPy's, through the script's
wrappers) against values recorded from SciPy 1.10, its reading of a swap run in parts, and
its rank test's groups."""
import importlib.util
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = importlib.util.spec_from_file_location(
    "iant_swap_report", os.path.join(HERE, "..", "..", "scripts", "iant_swap_report.py"))
report = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(report)

X = [3.1, 4.5, 2.2, 5.9, 4.4, 3.8, 5.0]
Y = [2.9, 4.0, 2.5, 5.1, 3.6, 3.9, 4.2]


class Statistics(unittest.TestCase):
    # 1e-9 leaves room for another SciPy's order of the sums; the values are SciPy 1.10's.
    def test_t_distribution(self):
        self.assertAlmostEqual(report.t_two_sided_p(2.0, 10), 0.07338803477074039, delta=1e-9)
        self.assertAlmostEqual(report.t_quantile_975(99), 1.9842169515086827, delta=1e-9)
        self.assertAlmostEqual(report.t_quantile_975(4), 2.7764451051977987, delta=1e-9)

    def test_two_sample_t_pools_the_variance(self):
        t, dof, p = report.ttest_ind(X, Y)
        self.assertEqual(dof, 12)
        self.assertAlmostEqual(t, 0.6825788838515429, delta=1e-12)
        self.assertAlmostEqual(p, 0.5078359749491944, delta=1e-9)

    def test_paired_t(self):
        t, dof, p = report.ttest_rel(X, Y)
        self.assertEqual(dof, 6)
        self.assertAlmostEqual(t, 2.219386328622323, delta=1e-12)
        self.assertAlmostEqual(p, 0.06825555818494661, delta=1e-9)

    def test_spearman_gives_ties_their_mean_rank(self):
        self.assertEqual(report.ranks([1, 2, 2, 3]), [1.0, 2.5, 2.5, 4.0])
        rho, p = report.spearman([1, 2, 2, 3, 5, 4, 7, 6], [2, 1, 3, 3, 6, 5, 8, 7])
        self.assertAlmostEqual(rho, 0.9457831325301204, delta=1e-12)
        self.assertAlmostEqual(p, 0.000382396744010001, delta=1e-9)

    def test_mean_ci_is_the_t_interval(self):
        m, sd, ci = report.mean_ci([1.0, 2.0, 3.0, 4.0, 5.0])
        self.assertAlmostEqual(m, 3.0)
        self.assertAlmostEqual(sd, 2.5 ** 0.5)
        self.assertAlmostEqual(ci, 2.7764451051977987 * 2.5 ** 0.5 / 5 ** 0.5, delta=1e-9)


def write_csv(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("replicate,ok,collected\n")
        for r, ok, c in rows:
            f.write(f"{r},{ok},{c}\n")


class Reading(unittest.TestCase):
    def test_a_swap_in_parts_is_one_run_by_replicate(self):
        with tempfile.TemporaryDirectory() as d:
            write_csv(os.path.join(d, "a", "evaluations.csv"), [(0, 1, 10), (1, 1, 11)])
            write_csv(os.path.join(d, "a", "part-2", "evaluations.csv"), [(2, 1, 12), (3, 0, 99)])
            write_csv(os.path.join(d, "b", "part-2", "evaluations.csv"), [(2, 1, 20)])
            runs = report.swap_runs(d)
            # A failed evaluation (ok 0) is left out; a genome with parts alone is read.
            self.assertEqual(runs, {"a": {0: 10.0, 1: 11.0, 2: 12.0}, "b": {2: 20.0}})

    def test_the_swap_table_pairs_by_layout_and_e_gets_its_own(self):
        with tempfile.TemporaryDirectory() as d:
            iant = os.path.join(d, "iant")
            write_csv(os.path.join(iant, "a", "evaluations.csv"), [(0, 1, 10), (1, 1, 20), (2, 1, 30), (3, 1, 40)])
            write_csv(os.path.join(iant, "b", "evaluations.csv"), [(0, 1, 11), (1, 1, 22), (2, 1, 31), (3, 1, 42)])
            write_csv(os.path.join(iant, "e", "part-0", "evaluations.csv"), [(0, 1, 12), (1, 1, 21)])
            text = report.swap_in_iant(d)
            main, more = text.split("With (e)")
            # (b) on all 4 layouts: mean 26.5 against 25, +6.0%; the paired differences 1, 2, 1, 2.
            self.assertIn("| (b) grid, the lab's measured errors | 4 | 26.5 ", main)
            self.assertIn("| +6.0% | +1.5 ± ", main)
            self.assertNotIn("(e)", main)
            # With (e): every genome on (e)'s 2 layouts.
            self.assertIn("| (a) error-free grid | 2 | 15.0 ", more)
            self.assertIn("| (e) evolved in iant.yaml from (a), (b) and (c) | 2 | 16.5 ", more)

    def test_rank_test_reports_the_groups_apart(self):
        with tempfile.TemporaryDirectory() as d:
            rank = os.path.join(d, "rank")
            os.makedirs(rank)
            genomes = [f"runs/x/grid/g{k}.yaml" for k in range(5)] + \
                      [f"runs/x/rank/d-genomes/gen-00{k}-best.yaml" for k in range(4)]
            with open(os.path.join(rank, "genomes.txt"), "w") as f:
                f.write("\n".join(genomes) + "\n")
            # The grids rank the grid genomes as the iAnt world does and (d)'s in reverse.
            iant = [100, 110, 120, 130, 140, 10, 20, 30, 40]
            grid = [100, 110, 120, 130, 140, 40, 30, 20, 10]
            for i in range(len(genomes)):
                for w, v in (("iant", iant[i]), ("iant-grid", grid[i]), ("iant-grid-measured", grid[i]),
                             ("iant-grid-calibrated", grid[i])):
                    with open(os.path.join(rank, f"{i + 1}.{w}.json"), "w") as f:
                        json.dump({"mean": v}, f)
            text = report.rank_test(d)
            blocks = text.split("Rank test over ")[1:]
            self.assertEqual([b.split(" genomes")[0] for b in blocks], ["9", "5", "4"])
            self.assertIn("| iant-grid | 1.000 |", blocks[1])
            self.assertIn("| iant-grid | -1.000 |", blocks[2])


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
