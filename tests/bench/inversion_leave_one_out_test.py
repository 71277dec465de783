#!/usr/bin/env python3
"""Tests of bench/inversion_leave_one_out.py's inversion against closed forms."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_module import load  # noqa: E402

loo = load("inversion_leave_one_out")


class InversionLeaveOneOut(unittest.TestCase):
    def test_a_line_is_inverted_exactly_by_both_interpolations(self):
        x = [0.60, 0.61, 0.625, 0.63, 0.64]
        y = [3.0 + 50.0 * (v - 0.60) for v in x]
        for target in (3.1, 3.7, 4.9):
            want = 0.60 + (target - 3.0) / 50.0
            self.assertAlmostEqual(loo.invert(x, y, target), want, delta=1e-12)
            self.assertAlmostEqual(loo.linear_inverse(x, y, target), want, delta=1e-12)
        self.assertIsNone(loo.invert(x, y, 2.9))  # outside: not extrapolated
        self.assertIsNone(loo.invert(x, y, 5.1))

    def test_the_cubic_passes_through_the_knots(self):
        x = [0.60, 0.62, 0.63, 0.635, 0.64]
        y = [math.log(v) for v in (6.5e-9, 5.3e-8, 4.6e-7, 3.8e-6, 1.0e-4)]
        for xi, yi in zip(x, y):
            self.assertAlmostEqual(loo.invert(x, y, yi), xi, delta=1e-12)

    def test_the_rising_run_around_the_crossing_is_taken_as_invert_does(self):
        # A fall far from the target (0.60 -> 0.61) is left out; the run 0.61 .. 0.64 is kept.
        x = [0.60, 0.61, 0.62, 0.63, 0.64]
        y = [2.0, 1.0, 1.5, 2.5, 3.0]
        rx, ry = loo.rising_run(x, y, 2.2)
        self.assertEqual(rx, [0.61, 0.62, 0.63, 0.64])
        self.assertEqual(ry, [1.0, 1.5, 2.5, 3.0])
        self.assertEqual(loo.rising_run(x, y, 9.0), (None, None))


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
