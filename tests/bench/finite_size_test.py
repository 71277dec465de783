#!/usr/bin/env python3
"""Tests of bench/finite_size.py's combination of seeds and its local exponents."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_module import load  # noqa: E402

fs = load("finite_size")


def run(sigma, pi, err=0.01):
    return {"sigma": sigma, "sigma_err": err * sigma, "pi": pi, "pi_err": err * pi,
            "temperature": 1.0, "temperature_err": 0.01}


class FiniteSize(unittest.TestCase):
    def test_combine_takes_the_larger_of_propagated_error_and_scatter(self):
        mean, err = fs.combine([run(1.0, 1.0), run(1.0, 1.0)], "sigma")
        self.assertAlmostEqual(mean, 1.0)
        self.assertAlmostEqual(err, math.sqrt(2) * 0.01 / 2)  # no scatter: the propagated error
        mean, err = fs.combine([run(1.0, 1.0), run(1.2, 1.0)], "sigma")
        self.assertAlmostEqual(mean, 1.1)
        self.assertAlmostEqual(err, 0.1)  # scatter SE: sqrt(0.02 / 1 / 2)

    def test_local_exponents_of_power_laws_are_their_exponents(self):
        groups = {}
        for gamma in (1e-5, 10 ** -4.5, 1e-4):
            groups[(500, "1", "0.05", 0.64, gamma)] = [run(gamma ** 0.6, gamma ** 0.5)]
            groups[(1728, "1", "0.05", 0.64, gamma)] = [run(gamma ** 0.9, gamma ** 0.8),
                                                       run(gamma ** 0.9, gamma ** 0.8)]
        # A rate only one N has is left out of the pairs.
        groups[(1728, "1", "0.05", 0.64, 1e-3)] = [run(1.0, 1.0)]
        lines = fs.local_exponents(groups, 500, 1728)
        self.assertEqual([(g0, g1) for _, g0, g1, _ in lines], [(1e-5, 10 ** -4.5),
                                                               (10 ** -4.5, 1e-4)])
        for _, g0, g1, cells in lines:
            got = [v for v, _ in cells]
            for g, want in zip(got, (0.6, 0.9, 0.5, 0.8)):
                self.assertAlmostEqual(g, want, places=9)
            # Error: two 1% errors in quadrature over ln 10^0.5.
            self.assertAlmostEqual(cells[0][1], math.hypot(0.01, 0.01) / math.log(10 ** 0.5))


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
