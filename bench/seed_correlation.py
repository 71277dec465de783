#!/usr/bin/env python3
"""The correlation of Sigma and Pi between seeds, against the runs' own (engine) correlation.

For every constant-volume state point with at least --min-runs runs in the given databases, the
sample correlation of the runs' means (Sigma_i, Pi_i) estimates the correlation of the errors of
one run's Sigma and Pi without any blocking: an independent check of `sigma_pi_corr`, which each
run computes from its own time series (engine/BlockingCovariance.hpp). Prints both per point
(the engine's as the mean over the runs that have it, schema 6 on), and the mean of the points'
seed correlations weighted by their runs less one.

  bench/seed_correlation.py docs/results/paper-linear*.sqlite docs/results/paper-hertz*.sqlite

Exit status 2 on bad arguments, 1 when no point has enough runs.
"""
import argparse
import math
import os
import sqlite3
import sys


def columns(db):
    return {r[1] for r in db.execute("PRAGMA table_info(results)")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("databases", nargs="+")
    ap.add_argument("--min-runs", type=int, default=4)
    a = ap.parse_args()
    if a.min_runs < 3:
        ap.error("--min-runs must be at least 3 (a correlation of two runs is +-1)")
    points, seen = {}, set()
    for path in a.databases:
        if not os.path.isfile(path):
            ap.error(f"{path}: no such database")
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        rho = "sigma_pi_corr" if "sigma_pi_corr" in columns(db) else "NULL"
        for law, n, nu, gamma, sigma, pi, corr, task in db.execute(
                f"SELECT law, n, nu, gamma, sigma, pi, {rho}, task_hash FROM results "
                "WHERE ensemble = 'constant-volume'"):
            if task in seen:  # one task in two campaigns or databases is one run
                continue
            seen.add(task)
            points.setdefault((law, n, nu, gamma), []).append((sigma, pi, corr))
    print(f"{'law':>7} {'N':>5} {'nu':>6} {'Gamma':>9} {'runs':>4} {'seeds rho':>10} "
          f"{'engine rho (runs)':>18}")
    pooled_xy = pooled_xx = pooled_yy = 0.0
    found = 0
    for (law, n, nu, gamma), runs in sorted(points.items()):
        if len(runs) < a.min_runs:
            continue
        found += 1
        k = len(runs)
        ms = sum(r[0] for r in runs) / k
        mp = sum(r[1] for r in runs) / k
        sxy = sum((r[0] - ms) * (r[1] - mp) for r in runs)
        sxx = sum((r[0] - ms) ** 2 for r in runs)
        syy = sum((r[1] - mp) ** 2 for r in runs)
        seeds = sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")
        if sxx > 0 and syy > 0:
            pooled_xy += seeds * (k - 1)
            pooled_xx += k - 1
        engine = [r[2] for r in runs if r[2] is not None]
        engine_text = (f"{sum(engine) / len(engine):.3f} ({len(engine)})" if engine else "-")
        print(f"{law:>7} {n:>5} {nu:>6.4g} {gamma:>9.3g} {k:>4} {seeds:>10.3f} "
              f"{engine_text:>18}")
    if found == 0:
        print(f"no point has {a.min_runs} runs", file=sys.stderr)
        return 1
    print(f"pooled over {found} points (weights: runs - 1): seeds rho "
          f"{pooled_xy / pooled_xx:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
