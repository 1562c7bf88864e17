"""Unit tests of experiments/hbf_exp/grouping.py: Table 2 and random ensembles."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "experiments"))
from hbf_exp import config as cfg  # noqa: E402
from hbf_exp import grouping  # noqa: E402


class GroupsTest(unittest.TestCase):
    def test_rank_ties_to_lower_index(self):
        self.assertEqual(grouping.rank({3: -1.0, 1: -1.0, 2: 5.0, 0: -9.0}), [2, 1, 3, 0])

    def test_spread(self):
        self.assertEqual(grouping.spread(12), list(range(12)))
        self.assertEqual(grouping.spread(8), [0, 1, 3, 4, 6, 7, 9, 10])
        self.assertEqual(grouping.spread(4), [0, 3, 6, 9])
        with self.assertRaises(ValueError):
            grouping.spread(13)

    def test_table2_on_32(self):
        # Pool member i has end performance -i: 0 .. 11 best, 20 .. 31 worst.
        groups = grouping.build_groups({i: -float(i) for i in range(32)})
        self.assertEqual(groups["best"], list(range(12)))
        self.assertEqual(groups["worst"], list(range(20, 32)))
        self.assertEqual(groups["good"], list(range(12)) + [20, 23, 26, 29])
        self.assertEqual(groups["mid"], [0, 1, 3, 4, 6, 7, 9, 10, 20, 21, 23, 24, 26, 27, 29, 30])
        self.assertEqual(groups["bad"], [0, 3, 6, 9] + list(range(20, 32)))
        for name in ("good", "mid", "bad"):
            self.assertEqual(len(groups[name]), 16)
        # Nested: bad's best part is in mid's, mid's in good's.
        self.assertTrue(set(groups["bad"][:4]) <= set(groups["mid"][:8]) <= set(groups["good"]))

    def test_table2_shuffled_performances(self):
        # Performances not in pool order: member i scores (i * 7) % 24.
        perf = {i: float((i * 7) % 24) for i in range(24)}
        order = grouping.rank(perf)
        groups = grouping.build_groups(perf)
        self.assertEqual(groups["best"], order[:12])
        self.assertEqual(groups["worst"], order[12:])
        self.assertEqual(groups["good"], sorted(order[:12] + [order[12 + p] for p in (0, 3, 6, 9)]))
        self.assertEqual(perf[groups["best"][0]], 23.0)

    def test_too_small_pool(self):
        with self.assertRaises(ValueError):
            grouping.build_groups({i: float(i) for i in range(23)})

    def test_group_ini(self):
        text = grouping.group_ini("pendulum.ini", [{"actor_lr": 0.001, "layer1": 400},
                                                   {"actor_lr": 0.0001, "layer1": 50}], ["a group"])
        ini = cfg.parse_ini(text)
        self.assertEqual(ini[""]["include"], "pendulum.ini")
        self.assertEqual(ini["run"]["members"], "2")
        self.assertEqual(ini["member.1"], {"actor_lr": "0.0001", "layer1": "50"})
        self.assertTrue(text.startswith("# a group\ninclude = pendulum.ini\n"))


class RandomEnsembleTest(unittest.TestCase):
    def test_seeded_and_in_range(self):
        a = grouping.random_ensemble(7)
        self.assertEqual(a, grouping.random_ensemble(7))
        self.assertNotEqual(a, grouping.random_ensemble(8))
        self.assertEqual(len(a), 16)
        for m in a:
            self.assertTrue(1e-4 <= m["actor_lr"] <= 1e-3)
            self.assertTrue(1e-4 <= m["critic_lr"] <= 1e-3)
            self.assertTrue(0.98 <= m["gamma"] <= 0.99)
            self.assertTrue(0.01 <= m["reward_scale"] <= 1.0)
            self.assertTrue(5 <= m["target_interval"] <= 50)
            self.assertTrue(50 <= m["layer1"] <= 400 and 50 <= m["layer2"] <= 400)
            self.assertIn(m["activation"], ("relu", "softmax"))
            self.assertNotIn("batch_size", m)
        self.assertEqual({m["activation"] for m in grouping.random_ensemble(1, 64)}, {"relu", "softmax"})
        b = grouping.random_ensemble(3, 4, vary_replay=True)
        for m in b:
            self.assertTrue(32 <= m["batch_size"] <= 512 and 32 <= m["replay_steps"] <= 512)

    def test_draw_value(self):
        class Fixed:
            def __init__(self, u):
                self.u = u

            def random(self):
                return self.u

        self.assertEqual(grouping.draw_value(Fixed(0.0), ("int", 5, 50)), 5)
        self.assertEqual(grouping.draw_value(Fixed(0.999999), ("int", 5, 50)), 50)
        self.assertAlmostEqual(grouping.draw_value(Fixed(0.5), ("log", 1e-4, 1e-2)), 1e-3)
        self.assertEqual(grouping.draw_value(Fixed(0.5), ("choice", "relu", "softmax")), "softmax")


if __name__ == "__main__":
    unittest.main()
