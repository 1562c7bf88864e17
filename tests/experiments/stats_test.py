"""Unit tests of experiments/hbf_exp/stats.py on hand-computed data."""

import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "experiments"))
from hbf_exp import stats  # noqa: E402


class MeanAndErrorTest(unittest.TestCase):
    def test_mean(self):
        self.assertEqual(stats.mean([1, 2, 3, 4]), 2.5)
        self.assertEqual(stats.mean([-779.0]), -779.0)
        with self.assertRaises(ValueError):
            stats.mean([])

    def test_sample_std_and_standard_error(self):
        # 1, 2, 3, 4: deviations +-1.5, +-0.5; sum of squares 5; s^2 = 5/3.
        self.assertAlmostEqual(stats.sample_std([1, 2, 3, 4]), math.sqrt(5 / 3), places=12)
        self.assertAlmostEqual(stats.standard_error([1, 2, 3, 4]), math.sqrt(5 / 3) / 2, places=12)
        # 10, 20, 30: s = 10, SE = 10 / sqrt(3).
        self.assertAlmostEqual(stats.standard_error([10, 20, 30]), 5.773502691896258, places=12)
        self.assertTrue(math.isnan(stats.standard_error([5])))

    def test_ci95(self):
        self.assertAlmostEqual(stats.ci95([10, 20, 30]), 1.96 * 5.773502691896258, places=12)
        self.assertAlmostEqual(stats.ci95([2, 4]), 1.96, places=12)  # s = sqrt(2), n = 2
        self.assertEqual(stats.ci95([7, 7, 7]), 0.0)


class EndPerformanceTest(unittest.TestCase):
    def test_last_ten(self):
        self.assertEqual(stats.end_performance(list(range(1, 13))), 7.5)  # mean of 3..12
        self.assertEqual(stats.end_performance([4, 8]), 6)  # fewer than 10: all
        self.assertEqual(stats.end_performance(list(range(1, 13)), window=2), 11.5)
        with self.assertRaises(ValueError):
            stats.end_performance([])

    def test_summary_over_runs(self):
        runs = [[0] * 5 + [10] * 10, [20] * 10, [30, 30]]  # ends 10, 20, 30
        s = stats.summarize_runs(runs)
        self.assertEqual(s.n, 3)
        self.assertAlmostEqual(s.mean, 20.0, places=12)
        self.assertAlmostEqual(s.ci, 1.96 * 10 / math.sqrt(3), places=12)

    def test_summary_by_points(self):
        # Points 2 and 3 (window 2): means 3 and 4; per-point SE 1 and 1.
        s = stats.summarize_runs([[1, 2, 3], [3, 4, 5]], window=2, method="points")
        self.assertAlmostEqual(s.mean, 3.5, places=12)
        self.assertAlmostEqual(s.ci, 1.96, places=12)
        with self.assertRaises(ValueError):
            stats.summarize_runs([[1]], method="median")

    def test_curve_band(self):
        means, widths = stats.curve_band([[1, 2, 3], [3, 4]])  # truncated to 2 points
        self.assertEqual(means, [2, 3])
        self.assertAlmostEqual(widths[0], 1.96, places=12)


class RegretTest(unittest.TestCase):
    def test_relative_regret_negative_returns(self):
        # Best -100: |(-100 - -200) / -100| = 1, |(-100 - -150) / -100| = 0.5.
        self.assertEqual(stats.relative_regret([-100, -200, -150]), [0.0, 1.0, 0.5])

    def test_relative_regret_paper_table4(self):
        # Table 4, pre-learned good: DCR-DC -770 is the best; DC -779.
        r = stats.relative_regret([-770, -779])
        self.assertAlmostEqual(r[1], 9 / 770, places=12)

    def test_average_relative_regret(self):
        sets = [
            {"A": -100, "B": -200, "C": -150},  # regrets 0, 1, 0.5
            {"A": 50, "B": 100, "C": 100, "D": 1},  # 0.5, 0, 0; D is not in every set
        ]
        rows = stats.average_relative_regret(sets)
        self.assertEqual([r[0] for r in rows], ["A", "C", "B"])  # 0.25, 0.25 (by name), 0.5
        self.assertAlmostEqual(rows[0][1], 0.25)
        self.assertAlmostEqual(rows[1][1], 0.25)
        self.assertAlmostEqual(rows[2][1], 0.5)
        self.assertEqual(rows[2][2], [1.0, 0.0])
        with self.assertRaises(ValueError):
            stats.relative_regret([0, -1])

    def test_marks(self):
        # Table 4, pre-learned good: best ensemble -770 +- 10.
        self.assertTrue(stats.within(-779, -770, 10))
        self.assertFalse(stats.within(-781, -770, 10))
        self.assertTrue(stats.within_or_above(-700, -770, 10))
        self.assertFalse(stats.within_or_above(-781, -770, 10))
        self.assertTrue(stats.within(-770, -770, float("nan")))
        self.assertFalse(stats.within(-771, -770, float("nan")))


if __name__ == "__main__":
    unittest.main()
