#!/usr/bin/env python3
"""How much the inversion's interpolation can move nu*: each direct constant-pressure point
inverted again with one grid node left out (the grid around it then twice as coarse), and the
monotone cubic's actual error on a smooth, steep, convex test curve on the same 0.005 grid.

The inversion interpolates ln Pi(nu) at fixed Gamma with the monotone cubic of
analysis/MonotoneInterpolant.cpp (mirrored in bench/ensemble_shift.py, whose copy this uses; the
full-grid column here reproduces `jamsweep invert`'s nu). Leaving out a node of the bracket says
how far a coarser grid would move nu*; a second-order interpolant on the finer grid is then
off by about a third of that. The test curve ln Pi = ln 1e-6 - 3 ln((0.645 - nu)/0.01) says how
far the cubic is from the truth where nothing is noisy, against the error `invert` reports for
the interpolation (half the difference from straight-line interpolation).

  bench/inversion_leave_one_out.py --flow docs/results/linear-flow-curves.csv \\
      --direct docs/results/linear-direct.csv

Exit status 2 on bad arguments.
"""
import argparse
import csv
import importlib.util
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("ensemble_shift",
                                               os.path.join(HERE, "ensemble_shift.py"))
es = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(es)


def value(x, y, d, at):
    j = min(len(x) - 2, max([0] + [i for i in range(len(x)) if x[i] <= at]))
    h = x[j + 1] - x[j]
    t = (at - x[j]) / h
    return ((2 * t ** 3 - 3 * t * t + 1) * y[j] + (t ** 3 - 2 * t * t + t) * h * d[j] +
            (-2 * t ** 3 + 3 * t * t) * y[j + 1] + (t ** 3 - t * t) * h * d[j + 1])


def invert(x, y, target):
    """nu* with ln Pi(nu*) = target on the rising nodes x, y; None outside them."""
    if not (y[0] <= target <= y[-1]):
        return None
    _, d = es.monotone_cubic(x, y)
    j = 0
    while j + 2 < len(x) and target > y[j + 1]:
        j += 1
    lo, hi = x[j], x[j + 1]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if value(x, y, d, mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def linear_inverse(x, y, target):
    j = 0
    while j + 2 < len(x) and target > y[j + 1]:
        j += 1
    return x[j] + (target - y[j]) / (y[j + 1] - y[j]) * (x[j + 1] - x[j])


def rising_run(x, y, target):
    """The run of rising nodes around the crossing of target, as `invert` uses."""
    for i in range(len(x) - 1):
        if y[i] <= target <= y[i + 1] and y[i + 1] > y[i]:
            first, last = i, i + 1
            while first > 0 and y[first - 1] < y[first]:
                first -= 1
            while last + 1 < len(x) and y[last + 1] > y[last]:
                last += 1
            return x[first:last + 1], y[first:last + 1]
    return None, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--flow", required=True)
    ap.add_argument("--direct", required=True)
    args = ap.parse_args()
    if es.missing([args.flow, args.direct], "inversion_leave_one_out.py"):
        return 2
    curves = es.read_flow_curves(args.flow)
    print("Direct constant-pressure points: nu* on the full grid, and its move when one node is")
    print("left out (direct - inverted is the report's deviation, for scale)")
    with open(args.direct) as f:
        for r in csv.DictReader(f):
            if r["compared"] != "1":
                continue
            gamma, pi_target = float(r["gamma"]), float(r["pi_target"])
            key = min(curves, key=lambda g: abs(math.log(g / gamma)))
            pts = sorted(curves[key])
            x, y = rising_run([p[0] for p in pts], [math.log(p[1]) for p in pts],
                              math.log(pi_target))
            if x is None:
                continue
            t = math.log(pi_target)
            full = invert(x, y, t)
            moves = []
            for k in range(1, len(x) - 1):
                v = invert(x[:k] + x[k + 1:], y[:k] + y[k + 1:], t)
                if v is not None and abs(v - full) > 1e-9:
                    moves.append("%.3f: %+.1e" % (x[k], v - full))
            print("  Pi* %-8.3g Gamma %-9.3g nu* %.5f (invert %s), direct - inverted %+.1e; "
                  "bracket %.3f..%.3f of %.3f..%.3f; without %s" % (
                      pi_target, gamma, full, "%.5f" % float(r["inverted_nu"]),
                      float(r["nu"]) - full, max(v for v in x if v <= full),
                      min(v for v in x if v >= full), x[0], x[-1],
                      ", ".join(moves) if moves else "(no inner node to leave out)"))
    print()
    print("Test curve ln Pi = ln 1e-6 - 3 ln((0.645 - nu)/0.01) on nu = 0.600, 0.605, ..., 0.640:")
    x = [0.60 + 0.005 * k for k in range(9)]

    def curve(v):
        return math.log(1e-6) - 3.0 * math.log((0.645 - v) / 0.01)

    y = [curve(v) for v in x]
    worst_actual = worst_half = 0.0
    last = []
    for k in range(1, 400):
        true = 0.60 + 0.04 * k / 400.0
        got = invert(x, y, curve(true))
        actual = abs(got - true)
        half = 0.5 * abs(got - linear_inverse(x, y, curve(true)))
        worst_actual, worst_half = max(worst_actual, actual), max(worst_half, half)
        if true >= 0.635:
            last.append((true, actual, half))
    print("  largest |cubic - truth| %.2e, largest reported interpolation term %.2e" % (
        worst_actual, worst_half))
    short = [r for r in last if r[1] > r[2]]
    print("  on the last interval (0.635..0.640, where the end slope acts): |cubic - truth| up to"
          " %.2e, reported term up to %.2e; the error exceeds the term at %d of %d targets"
          " (from nu = %s), by up to %.2f times" % (
              max(r[1] for r in last), max(r[2] for r in last), len(short), len(last),
              "%.4f" % short[0][0] if short else "-",
              max((r[1] / r[2] for r in short), default=1.0)))
    at = 0.63916
    got = invert(x, y, curve(at))
    print("  at nu = %.5f (the Gamma = 1e-5 direct point's nu*): |cubic - truth| %.2e, term %.2e"
          % (at, abs(got - at), 0.5 * abs(got - linear_inverse(x, y, curve(at)))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
