#!/usr/bin/env python3
"""Finite-size check: the seed-averaged Sigma, Pi and T of one model at two particle numbers.

Reads the results of the given databases through `jamsweep query --sql`, keeps one model
(law, eta, dt) at two values of N, combines the runs of each (N, nu, Gamma) as the analysis does
(mean over runs; error the larger of the propagated blocking errors and the standard error of
their scatter), and prints, where both N have the point, the ratio small/large of each observable
with its error and the deviation (small - large) / combined error.

  bench/finite_size.py docs/results/finite-size.sqlite docs/results/paper-linear*.sqlite
  bench/finite_size.py --small 500 --large 1728 --law linear DB...

Exit status 2 on bad arguments, 1 when no point is measured at both N.
"""
import argparse
import csv
import io
import math
import os
import subprocess
import sys

OBSERVABLES = [("sigma", "Sigma"), ("pi", "Pi"), ("temperature", "T")]
QUERY = ("SELECT law, n, eta, dt, nu, gamma, seed, sigma, sigma_err, pi, pi_err, temperature, "
         "temperature_err, ensemble, task_hash FROM results")


def combine(runs, key):
    """Mean of the runs and its error: max(propagated blocking error, scatter SE)."""
    values = [r[key] for r in runs]
    errors = [r[key + "_err"] for r in runs]
    n = len(values)
    mean = sum(values) / n
    propagated = math.sqrt(sum(e * e for e in errors)) / n
    if n < 2:
        return mean, propagated
    scatter = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1) / n)
    return mean, max(propagated, scatter)


def read(jamsweep, databases):
    rows, seen = [], set()
    for db in databases:
        out = subprocess.run([jamsweep, "query", db, "--format", "csv", "--sql", QUERY],
                             check=True, capture_output=True, text=True).stdout
        for r in csv.DictReader(io.StringIO(out)):
            if r["ensemble"] != "constant-volume":
                continue
            if r["task_hash"] in seen:  # one task in two campaigns or databases is one run
                continue
            seen.add(r["task_hash"])
            rec = {k: r[k] for k in ("law", "n", "eta", "dt", "nu", "gamma")}
            for key, _ in OBSERVABLES:
                rec[key] = float(r[key])
                rec[key + "_err"] = float(r[key + "_err"]) if r[key + "_err"] else float("nan")
            rows.append(rec)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("databases", nargs="+")
    ap.add_argument("--small", type=int, default=500)
    ap.add_argument("--large", type=int, default=1728)
    ap.add_argument("--law", default="linear")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--jamsweep", default=os.path.join(here, "..", "build", "cli", "jamsweep"))
    a = ap.parse_args()
    if a.small <= 0 or a.large <= 0 or a.small == a.large:
        ap.error("--small and --large must be two different positive particle numbers")
    for db in a.databases:
        if not os.path.isfile(db):
            ap.error(f"{db}: no such database")
    rows = [r for r in read(a.jamsweep, a.databases) if r["law"] == a.law]
    groups = {}
    for r in rows:
        key = (int(r["n"]), r["eta"], r["dt"], float(r["nu"]), float(r["gamma"]))
        groups.setdefault(key, []).append(r)
    print(f"{a.law}: N = {a.small} against N = {a.large} (ratio small/large; dev in combined sigma)")
    header = f"{'nu':>6} {'Gamma':>9} {'runs':>7}"
    for _, name in OBSERVABLES:
        header += f"  {name + ' ratio':>17} {'dev':>6}"
    print(header)
    found = 0
    for (n, eta, dt, nu, gamma), small in sorted(groups.items()):
        if n != a.small:
            continue
        large = groups.get((a.large, eta, dt, nu, gamma))
        if not large:
            continue
        found += 1
        line = f"{nu:>6.4g} {gamma:>9.3g} {len(small):>3}/{len(large):<3}"
        for key, _ in OBSERVABLES:
            ms, es = combine(small, key)
            ml, el = combine(large, key)
            ratio = ms / ml
            ratio_err = abs(ratio) * math.hypot(es / ms, el / ml)
            dev = (ms - ml) / math.hypot(es, el)
            line += f"  {ratio:>9.4f} ± {ratio_err:<6.4f}{dev:>+6.1f}"
        print(line)
    if found == 0:
        print(f"no (nu, Gamma) is measured at both N = {a.small} and N = {a.large}",
              file=sys.stderr)
        return 1
    print_local_exponents(local_exponents(groups, a.small, a.large), a.small, a.large)
    return 0


def local_exponents(groups, small, large):
    """d ln X / d ln Gamma between neighbouring rates that both N have, per N: how the size moves
    the exponents a fit of Sigma ~ Gamma^alpha and Pi ~ Gamma^beta would see."""
    both = {}
    for (n, eta, dt, nu, gamma) in groups:
        if n == small and (large, eta, dt, nu, gamma) in groups:
            both.setdefault((eta, dt, nu), []).append(gamma)
    lines = []
    for (eta, dt, nu), gammas in sorted(both.items()):
        gammas.sort()
        for g0, g1 in zip(gammas, gammas[1:]):
            cells = []
            for key, _ in OBSERVABLES[:2]:
                for n in (small, large):
                    m0, e0 = combine(groups[(n, eta, dt, nu, g0)], key)
                    m1, e1 = combine(groups[(n, eta, dt, nu, g1)], key)
                    span = math.log(g1 / g0)
                    slope = math.log(m1 / m0) / span
                    cells.append((slope, math.hypot(e0 / m0, e1 / m1) / span))
            lines.append((nu, g0, g1, cells))
    return lines


def print_local_exponents(lines, small, large):
    if not lines:
        return
    print()
    print(f"local exponents d ln X / d ln Gamma between neighbouring rates, N = {small} and {large}")
    print(f"{'nu':>6} {'Gamma from':>10} {'to':>9}  {'Sigma N=' + str(small):>15} "
          f"{'Sigma N=' + str(large):>15}  {'Pi N=' + str(small):>15} {'Pi N=' + str(large):>15}")
    for nu, g0, g1, cells in lines:
        text = "  ".join(" ".join(f"{v:>8.3f} ± {e:<4.3f}" for v, e in cells[i:i + 2])
                         for i in (0, 2))
        print(f"{nu:>6.4g} {g0:>10.3g} {g1:>9.3g}  {text}")


if __name__ == "__main__":
    sys.exit(main())
