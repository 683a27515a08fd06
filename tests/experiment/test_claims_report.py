#!/usr/bin/python3
"""scripts/claims_report.py: its verdicts, its fits, and the committed report against its data."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import claims_report as cr  # noqa: E402
import numpy as np  # noqa: E402


class Verdicts(unittest.TestCase):
    def test_an_interval_inside_the_sesoi_is_equal_one_across_it_inconclusive(self):
        self.assertEqual(cr.verdict(-0.5, 0.5, 1.0), "equal")
        self.assertEqual(cr.verdict(-0.5, 1.5, 1.0), "inconclusive")
        self.assertEqual(cr.verdict(1.0, 3.0, 1.0), "higher")
        self.assertEqual(cr.verdict(-3.0, -1.2, 1.0), "lower")

    def test_the_paired_bootstrap_centres_on_the_mean_difference(self):
        rng = np.random.default_rng(1)
        m, lo, hi = cr.paired([1.0, 1.2, 0.8, 1.1, 0.9] * 4, rng, 2000)
        self.assertAlmostEqual(m, 1.0)
        self.assertLess(lo, 1.0)
        self.assertGreater(hi, 1.0)
        self.assertGreater(lo, 0.85)


class Logistic(unittest.TestCase):
    def test_the_fit_finds_where_half_the_worlds_are_climbed(self):
        x = np.repeat([18.0, 22.0, 26.0, 30.0], 20)
        y = np.concatenate([np.ones(20), np.r_[np.ones(18), np.zeros(2)], np.r_[np.ones(10), np.zeros(10)], np.zeros(20)])
        a, b = cr.logistic(x, y)
        self.assertLess(b, 0.0)
        self.assertAlmostEqual(cr.climb_slope(a, b, 0.5), 26.0, delta=1.0)
        self.assertLess(cr.climb_slope(a, b, 0.9), cr.climb_slope(a, b, 0.5))

    def test_separated_data_still_give_a_finite_slope_between_the_last_climb_and_the_first_failure(self):
        x = np.repeat([18.0, 22.0, 26.0], 10)
        y = np.concatenate([np.ones(20), np.zeros(10)])
        a, b = cr.logistic(x, y)
        s = cr.climb_slope(a, b, 0.5)
        self.assertTrue(math.isfinite(s))
        self.assertGreater(s, 22.0)
        self.assertLess(s, 26.0)


class CommittedReport(unittest.TestCase):
    def test_claims_md_and_the_readmes_table_are_what_the_committed_runs_give(self):
        d = os.path.join(ROOT, "docs", "experiments", "claims")
        r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "claims_report.py"), d, "--check",
                            "--readme", os.path.join(ROOT, "README.md")], capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_a_changed_number_is_caught(self):
        d = os.path.join(ROOT, "docs", "experiments", "claims")
        with tempfile.TemporaryDirectory() as t:
            with open(os.path.join(d, "runs.csv")) as f:
                rows = list(csv.reader(f))
            col = rows[0].index("climbed")
            rows[1][col] = "0" if rows[1][col] == "1" else "1"
            with open(os.path.join(t, "runs.csv"), "w", newline="") as f:
                csv.writer(f).writerows(rows)
            with open(os.path.join(d, "claims.md")) as f, open(os.path.join(t, "claims.md"), "w") as g:
                g.write(f.read())
            r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "claims_report.py"), t, "--check"],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main()
