#!/usr/bin/env python3
"""Tests of bench/ensemble_shift.py's arithmetic against closed forms."""
import math
import os
import random
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_module import load  # noqa: E402

es = load("ensemble_shift")


class EnsembleShift(unittest.TestCase):
    def test_gaussian_samples_give_half_the_variance_times_the_slope(self):
        # For a Gaussian, -ln<exp(-L' x)> / L' = -L' var / 2 exactly, so the shift is L' var / 2.
        # Antithetic pairs make the sample's odd moments vanish; the sample variance is used.
        rng = random.Random(7)
        half = [rng.gauss(0.0, 9e-4) for _ in range(100000)]
        samples = [0.64 + x for x in half] + [0.64 - x for x in half]
        var = sum(x * x for x in half) / len(half)
        got = es.shift(samples, 0.64, 700.0, 0.0)
        # Fourth cumulant of a finite sample: a relative departure of order 1e-2 at L' std = 0.63.
        self.assertAlmostEqual(got / (0.5 * 700.0 * var), 1.0, delta=0.01)

    def test_two_point_distribution_with_curvature_matches_the_closed_form(self):
        # nu = mean +- d with equal weight: <exp(-L)> = exp(-C d^2/2) cosh(L' d), and the shift
        # solves L' x + C x^2 / 2 = C d^2 / 2 - ln cosh(L' d) for x = -shift.
        d, slope, curv = 1e-3, 600.0, 5e4
        samples = [0.64 - d, 0.64 + d]
        target = 0.5 * curv * d * d - math.log(math.cosh(slope * d))
        x = (-slope + math.sqrt(slope * slope + 2 * curv * target)) / curv
        self.assertAlmostEqual(es.shift(samples, 0.64, slope, curv), -x, delta=1e-12)
        self.assertGreater(es.shift(samples, 0.64, slope, curv), 0.0)

    def test_production_starts_after_the_equilibration_step_as_the_engine_counts(self):
        # Gamma dt = 0.001, a sample every 10 steps: equilibration to strain 1 is 1000 steps, and
        # the sample at step 1000 (strain 1 to rounding) is the equilibration's last.
        steps = [10 * (i + 1) for i in range(1100)]
        strain = [0.001 * s for s in steps]
        self.assertEqual(es.production_start(strain, 0.001, 1.0), 100)
        self.assertEqual(steps[100], 1010)
        # Samples not on the boundary: every 7 steps, equilibration 1000 steps; 994 < 1000 < 1001.
        steps = [7 * (i + 1) for i in range(300)]
        strain = [0.001 * s for s in steps]
        start = es.production_start(strain, 0.001, 1.0)
        self.assertEqual((steps[start - 1], steps[start]), (994, 1001))
        # A Gamma dt that is not a round number: ceil(E / (Gamma dt) - 1e-9) as in the engine,
        # 1264912 steps at Gamma = 10^-4.5, dt = 0.05, E = 2; the first sample after it, every 20.
        gdt = 10 ** -4.5 * 0.05
        steps = [20 * (i + 1) for i in range(80000)]
        strain = [gdt * s for s in steps]
        start = es.production_start(strain, gdt, 2.0)
        self.assertEqual(steps[start], 1264920)
        self.assertEqual(steps[start - 1], 1264900)
        # And a run whose equilibration ends on a sample: E = 1264900 steps' strain exactly.
        start = es.production_start(strain, gdt, 1264900 * gdt)
        self.assertEqual(steps[start], 1264920)
        # No equilibration: every sample counts; no sample: nothing.
        self.assertEqual(es.production_start(strain, gdt, 0.0), 0)
        self.assertEqual(es.production_start([], gdt, 2.0), 0)

    def test_k_of_blocks_averages_whole_blocks(self):
        # Samples every 0.01 strain; Pi alternates between 1 and e in runs of 10 samples (0.1
        # strain), and one extra sample at the end makes no whole block.
        strain = [1.0 + 0.01 * (i + 1) for i in range(1001)]
        pi = [1.0 if (i // 10) % 2 == 0 else math.e for i in range(1001)]
        # Blocks of one run (0.1 strain): K = ln((1 + e)/2) - 1/2, the two levels.
        k, block = es.block_k(pi, strain, 0.1)
        self.assertAlmostEqual(block, 0.1, delta=1e-9)
        self.assertAlmostEqual(k, math.log((1 + math.e) / 2) - 0.5, delta=1e-12)
        # Blocks of two runs average the levels away: K = 0.
        k, _ = es.block_k(pi, strain, 0.2)
        self.assertAlmostEqual(k, 0.0, delta=1e-12)
        # Blocks of single samples: K of the samples themselves.
        k, block = es.block_k(pi, strain, 0.001)
        self.assertAlmostEqual(block, 0.01, delta=1e-9)
        mean = sum(pi) / len(pi)
        self.assertAlmostEqual(k, math.log(mean) - sum(math.log(p) for p in pi) / len(pi),
                               delta=1e-12)
        # Too few production samples, or blocks longer than half the run: no estimate.
        self.assertIsNone(es.block_k(pi[:150], strain[:150], 0.1))
        self.assertIsNone(es.block_k(pi, strain, 6.0))

    def test_a_file_that_is_not_a_database_is_bad_input(self):
        import contextlib
        import io
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".sqlite") as f:
            f.write("not sqlite\n" * 100)
            f.flush()
            err = io.StringIO()
            with self.assertRaises(SystemExit) as done, contextlib.redirect_stderr(err):
                es.done_tasks(f.name, "SELECT nu FROM tasks")
            self.assertEqual(done.exception.code, 2)
            self.assertIn("not a jamsweep database", err.getvalue())
            self.assertEqual(err.getvalue().count("\n"), 1)

    def test_no_fluctuation_no_shift(self):
        self.assertAlmostEqual(es.shift([0.64] * 10, 0.64, 800.0, 1e4), 0.0, delta=1e-15)

    def test_cubic_slopes_are_the_node_slopes_at_the_nodes_and_consistent_between(self):
        x = [0.62, 0.63, 0.635, 0.64, 0.645]
        y = [math.log(v) for v in (5.3e-8, 4.6e-7, 3.8e-6, 1.0e-4, 5e-4)]
        delta, d = es.monotone_cubic(x, y)
        # The same slopes by hand as tests/analysis/MonotoneInterpolantTest.cpp holds the C++ to:
        # inside, (w0 + w1) / (w0/d0 + w1/d1) = 9/7 on x = 0, 1, 3, y = 0, 1, 5 (9/6.5 with the
        # weights swapped).
        _, hd = es.monotone_cubic([0.0, 1.0, 3.0], [0.0, 1.0, 5.0])
        self.assertAlmostEqual(hd[1], 9.0 / 7.0, delta=1e-12)
        # End slopes: the limited three-point formula, exact on a quadratic (as in the C++).
        qx = [0.0, 0.5, 1.5, 2.0]
        _, qd = es.monotone_cubic(qx, [(v + 1) ** 2 for v in qx])
        self.assertAlmostEqual(qd[0], 2.0, delta=1e-12)
        self.assertAlmostEqual(qd[-1], 6.0, delta=1e-12)
        self.assertEqual(es.end_slope(1.0, 1.0, 0.1, 4.9), 0.0)  # wrong sign: flat
        self.assertEqual(es.end_slope(1.0, 1.0, 1.0, -11.0), 3.0)  # a turn: at most 3 d0
        # Interior: the weighted harmonic mean lies between the neighbouring secants.
        for i in range(1, len(x) - 1):
            self.assertTrue(min(delta[i - 1], delta[i]) <= d[i] <= max(delta[i - 1], delta[i]))
        for i in range(len(x) - 1):
            self.assertAlmostEqual(es.cubic_slopes(x, y, d, x[i])[1], d[i], delta=1e-9 * abs(d[i]))
        # The second derivative is the derivative of the first (central difference).
        at, h = 0.6385, 1e-7
        up, down = es.cubic_slopes(x, y, d, at + h)[1], es.cubic_slopes(x, y, d, at - h)[1]
        self.assertAlmostEqual(es.cubic_slopes(x, y, d, at)[2], (up - down) / (2 * h),
                               delta=1e-4 * abs(es.cubic_slopes(x, y, d, at)[2]) + 1.0)
        # And the first integrates the values: the cubic rises from y[2] to y[3] over [x2, x3].
        n = 2000
        step = (x[3] - x[2]) / n
        integral = sum(es.cubic_slopes(x, y, d, x[2] + (k + 0.5) * step)[1] for k in range(n))
        self.assertAlmostEqual(integral * step, y[3] - y[2], delta=1e-6)


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
