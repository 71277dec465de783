#!/usr/bin/env python3
"""Ensemble shift: how far a constant-pressure run's mean nu should lie above the constant-volume nu
that gives the same mean Pi, predicted from the run's own fluctuations of nu.

At constant volume Pi fluctuates at fixed nu; at constant pressure nu fluctuates at fixed Pi. In a
finite box the two means are not each other's inverse. Model: the slow structural fluctuation s
multiplies Pi, Pi = exp(L(nu) + s), with L = ln Pi(nu) of the constant-volume curve up to a constant
and s independent of nu. Then:
  - at constant pressure Pi* the run samples nu_t = L^-1(ln Pi* - s_t), so s_t = ln Pi* - L(nu_t);
  - at constant volume <Pi>(nu) = exp(L(nu)) <exp s>, so the inversion finds
    L(nu_inv) = -ln < exp(-L(nu_t)) >, the average over the run's own samples;
  - the shift <nu_t> - nu_inv is > 0 where L rises and exp(-L) is convex (L'' < L'^2). To
    second order it is (1/2) var(nu) (L' - L''/L'): a difference of ensembles, which the
    fluctuations of a finite box make.
No free parameter: var(nu) and its distribution come from the run file, L' and L'' from the
constant-volume flow curves at the run's Gamma (the monotone cubic of `jamsweep invert`, mirrored
here; and, as a range, the secants of the bracketing interval and its neighbours).

The same model predicts the shift from the other side, from constant-volume runs at the same Gamma
(--cv DB...): K = ln<Pi> - <ln Pi> = ln<exp s> - <s>, so the shift is K / L' to first order and
K / L' (1 - L''/L'^2) to second. Pi is averaged over
blocks of the barostat's effective time first, tau_gamma / (L' nu) in strain (the feedback
d ln L_z/dt = (P - Pi*)/(Pi* tau) acting on a Pi that moves by L' nu per unit ln V): faster
fluctuations show at constant pressure as Pi, not as nu. A constant-volume run sits at a grid nu,
not at the constant-pressure run's nu, so this is an estimate at a neighbouring state.

  bench/ensemble_shift.py --flow docs/results/linear-flow-curves.csv \\
      --direct docs/results/linear-direct.csv campaigns/constant-pressure.sqlite
  bench/ensemble_shift.py --k-by-n campaigns/finite-size*.sqlite campaigns/paper-linear*.sqlite

Needs each run's HDF5 run file beside its database (<db stem>.runs/), and h5dump. Runs whose file
is gone are listed and skipped. Exit status 2 on bad arguments, 1 when no run file is found.
"""
import argparse
import bisect
import csv
import math
import os
import sqlite3
import subprocess
import sys
import tempfile


def end_slope(h0, h1, d0, d1):
    """The limited three-point end slope of analysis/MonotoneInterpolant.cpp (Moler's pchip)."""
    d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if d * d0 <= 0:
        return 0.0
    if d0 * d1 < 0 and abs(d) > 3 * abs(d0):
        return 3 * d0
    return d


def monotone_cubic(x, y):
    """Node slopes as analysis/MonotoneInterpolant.cpp: limited three-point ends, weighted
    harmonic means inside."""
    n = len(x)
    delta = [(y[i + 1] - y[i]) / (x[i + 1] - x[i]) for i in range(n - 1)]
    d = [0.0] * n
    if n == 2:
        d[0] = d[1] = delta[0]
    else:
        d[0] = end_slope(x[1] - x[0], x[2] - x[1], delta[0], delta[1])
        d[-1] = end_slope(x[-1] - x[-2], x[-2] - x[-3], delta[-1], delta[-2])
    for i in range(1, n - 1):
        if delta[i - 1] * delta[i] <= 0:
            continue
        h0, h1 = x[i] - x[i - 1], x[i + 1] - x[i]
        w0, w1 = 2 * h1 + h0, h1 + 2 * h0
        d[i] = (w0 + w1) / (w0 / delta[i - 1] + w1 / delta[i])
    return delta, d


def cubic_slopes(x, y, d, at):
    """First and second derivative of the Hermite cubic at `at`."""
    j = min(len(x) - 2, max([0] + [i for i in range(len(x)) if x[i] <= at]))
    h = x[j + 1] - x[j]
    t = (at - x[j]) / h
    d1 = ((6 * t * t - 6 * t) * (y[j] - y[j + 1]) / h + (3 * t * t - 4 * t + 1) * d[j] +
          (3 * t * t - 2 * t) * d[j + 1])
    d2 = ((12 * t - 6) * (y[j] - y[j + 1]) / h + (6 * t - 4) * d[j] + (6 * t - 2) * d[j + 1]) / h
    return j, d1, d2


def shift(samples, mean, slope, curvature):
    """<nu> - nu_inv with L(nu) = slope (nu - mean) + curvature (nu - mean)^2 / 2."""
    def ell(v):
        return slope * v + 0.5 * curvature * v * v
    # -ln <exp(-L)>, with the largest exponent factored out against overflow.
    exps = [-ell(v - mean) for v in samples]
    top = max(exps)
    target = -(top + math.log(sum(math.exp(e - top) for e in exps) / len(exps)))
    # The root of C x^2/2 + L' x = target on the rising branch through 0, in the form that stays
    # accurate when C is small.
    disc = slope * slope + 2 * curvature * target
    if slope <= 0 or disc < 0:
        raise ValueError("ln Pi(nu) does not rise through the run's mean nu")
    return -2 * target / (slope + math.sqrt(disc))


def read_series(path, name, workdir):
    out = os.path.join(workdir, name + ".txt")
    subprocess.run(["h5dump", "-d", "/observables/%s/value" % name, "-y", "-w", "0", "-m", "%.17g",
                    "-o", out, path], check=True, stdout=subprocess.DEVNULL)
    values = []
    with open(out) as f:
        for line in f:
            line = line.strip().rstrip(",")
            if line and (line[0].isdigit() or line[0] == "-"):
                values.append(float(line))
    os.remove(out)
    return values


def production_start(strain, gamma_dt, equilibrate):
    """The index of the first production sample, as the engine counts them: the samples after step
    k = ceil(equilibrate / (Gamma dt) - 1e-9) (engine/SimulationConfig.cpp; the sample at step k,
    at strain equilibrate itself, is the equilibration's last and is not in the run's means). A
    sample's strain is Gamma dt times its step, so those are the samples above (k + 1/2) Gamma dt.
    Gamma and dt are the task's, from its database."""
    k = math.ceil(equilibrate / gamma_dt - 1e-9)
    return bisect.bisect_right(strain, (k + 0.5) * gamma_dt)


def production_series(path, name, equilibrate, gamma_dt, workdir):
    """(values, strains) of the run file's production samples of one observable."""
    values = read_series(path, name, workdir)
    strain = read_series(path, "strain", workdir)
    start = production_start(strain, gamma_dt, equilibrate)
    return values[start:], strain[start:]


def read_flow_curves(path):
    """{Gamma: [(nu, Pi), ...]} from a report's <law>-flow-curves.csv."""
    curves = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            curves.setdefault(float(r["gamma"]), []).append((float(r["nu"]), float(r["pi"])))
    return curves


def missing(paths, program):
    """The first path that is not a file, said on stderr; None if all are there."""
    for p in paths:
        if not os.path.isfile(p):
            print("%s: no such file: %s" % (program, p), file=sys.stderr)
            return p
    return None


def barostat_strain(path):
    """tau_gamma of the run, from its parameters group (0.5, the default, if absent)."""
    out = subprocess.run(["h5dump", "-a", "/parameters/barostat_strain", path],
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        line = line.strip()
        if line.startswith("(0):"):
            return float(line.split(":", 1)[1])
    return 0.5


def block_k(prod, strain, block_strain):
    """K = ln<Pi> - <ln Pi> over production samples (equally spaced in strain), Pi averaged over
    whole blocks of about block_strain first (at least one sample); with the block's strain.
    None with fewer than 200 samples."""
    if len(prod) < 200:
        return None
    spacing = (strain[-1] - strain[0]) / (len(strain) - 1)
    per = max(1, int(round(block_strain / spacing)))
    blocks = [sum(prod[i:i + per]) / per for i in range(0, len(prod) - per + 1, per)]
    blocks = [b for b in blocks if b > 0]
    if len(blocks) < 2:
        return None  # blocks longer than the run, or no positive Pi
    k = math.log(sum(blocks) / len(blocks)) - sum(math.log(b) for b in blocks) / len(blocks)
    return k, per * spacing


def cv_estimates(databases, gamma, slope, curvature, tau_gamma, nu_cp):
    """K / L' (1 - L''/L'^2), to second order, from the constant-volume run files at this Gamma."""
    lines = []
    block_strain = tau_gamma / (slope * nu_cp)
    for db in databases:
        rows = done_tasks(db, "SELECT nu, seed, equilibrate_strain, run_file, gamma, dt FROM tasks "
                          "WHERE ensemble = 'constant-volume' AND status = 'done' "
                          "ORDER BY nu, seed")
        rows = [r for r in rows if abs(math.log(r[4] / gamma)) < 1e-6]
        runs_dir = os.path.splitext(db)[0] + ".runs"
        for nu, seed, equilibrate, run_file, run_gamma, dt in rows:
            path = os.path.join(runs_dir, run_file)
            if not os.path.isfile(path):
                continue
            with tempfile.TemporaryDirectory() as work:
                pi, strain = production_series(path, "pi", equilibrate, run_gamma * dt, work)
            measured = block_k(pi, strain, block_strain)
            if measured is None:
                continue
            k, block = measured
            lines.append("%19s CV side, nu %.3f seed %d (%s): K = %.3f over blocks of "
                         "strain %.2g, shift %.2e" % (
                             "", nu, seed, os.path.basename(db), k, block,
                             k / slope * (1 - curvature / slope ** 2)))
    return lines


def k_groups(databases, block_strain):
    """({(nu, Gamma, N): [K of each run]}, the number of finished runs without a run file), over
    the constant-volume runs of the databases."""
    groups = {}
    skipped = 0
    for db in databases:
        rows = done_tasks(db, "SELECT nu, gamma, n, equilibrate_strain, run_file, dt FROM tasks "
                          "WHERE ensemble = 'constant-volume' AND status = 'done' "
                          "ORDER BY nu, gamma, n, seed")
        runs_dir = os.path.splitext(db)[0] + ".runs"
        for nu, gamma, n, equilibrate, run_file, dt in rows:
            path = os.path.join(runs_dir, run_file)
            if not os.path.isfile(path):
                skipped += 1
                continue
            with tempfile.TemporaryDirectory() as work:
                measured = block_k(*production_series(path, "pi", equilibrate, gamma * dt, work),
                                   block_strain)
            if measured is not None:
                groups.setdefault((round(nu, 6), gamma, n), []).append(measured[0])
    return groups, skipped


def k_table(databases, block_strain):
    """K = ln<Pi> - <ln Pi> of every constant-volume run file in the databases, averaged per
    (nu, Gamma, N), and, where two N share a point, their ratio: the fluctuation asymmetry that
    makes the ensembles differ, and how it goes with the box. For a finite-size effect it falls
    about as 1/N. False (and a line on stderr) if no run file is found."""
    groups, skipped = k_groups(databases, block_strain)
    if not groups:
        print("ensemble_shift.py: no constant-volume run file found (%d finished runs have none)" %
              skipped, file=sys.stderr)
        return False
    print("K = ln<Pi> - <ln Pi> of the constant-volume run files, Pi over blocks of strain %g "
          "(%d finished runs without a run file skipped)" % (block_strain, skipped))
    print("%7s %9s %6s %5s %16s" % ("nu", "Gamma", "N", "runs", "K"))
    points = sorted(groups)

    def mean_se(ks):
        mean = sum(ks) / len(ks)
        se = (math.sqrt(sum((k - mean) ** 2 for k in ks) / (len(ks) - 1) / len(ks))
              if len(ks) > 1 else float("nan"))
        return mean, se

    for key in points:
        mean, se = mean_se(groups[key])
        print("%7.4g %9.3g %6d %5d %8.4f +- %.4f" % (key[0], key[1], key[2], len(groups[key]),
                                                     mean, se))
    print("ratios of K between particle numbers at the same point, with the error from the seeds'"
          " scatter (nan where a side has one run); 1/N would give N2/N1:")
    for nu, gamma, n in points:
        for nu2, gamma2, n2 in points:
            if (nu2, gamma2) == (nu, gamma) and n2 > n:
                a, ea = mean_se(groups[(nu, gamma, n)])
                b, eb = mean_se(groups[(nu2, gamma2, n2)])
                ratio = a / b
                print("  nu %.4g Gamma %.3g: K(N=%d)/K(N=%d) = %.2f +- %.2f (N ratio %.2f)" % (
                    nu, gamma, n, n2, ratio, ratio * math.hypot(ea / a, eb / b), n2 / n))
    return True


def done_tasks(db, query):
    """The rows of a read-only query on a campaign database; a one-line error and exit status 2
    if it is not one."""
    try:
        con = sqlite3.connect("file:%s?mode=ro" % os.path.abspath(db), uri=True)
        try:
            return con.execute(query).fetchall()
        finally:
            con.close()
    except sqlite3.Error as e:
        print("ensemble_shift.py: %s: not a jamsweep database (%s)" % (db, e), file=sys.stderr)
        raise SystemExit(2)  # bad input, as a missing file


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--flow", help="constant-volume flow curves CSV (report)")
    ap.add_argument("--direct", help="direct-vs-inversion CSV (report)")
    ap.add_argument("--cv", nargs="*", default=[], metavar="DB",
                    help="constant-volume databases whose run files give the other estimate")
    ap.add_argument("--k-by-n", nargs="*", default=None, metavar="DB",
                    help="instead: K of every constant-volume run file in these databases, per "
                    "(nu, Gamma, N), and its ratio between N")
    ap.add_argument("--block-strain", type=float, default=0.001,
                    help="with --k-by-n: the block length in strain (default 0.001)")
    ap.add_argument("databases", nargs="*", help="constant-pressure campaign databases")
    args = ap.parse_args()
    if args.k_by_n is not None:
        if not args.k_by_n:
            ap.error("--k-by-n needs constant-volume databases")
        if args.databases or args.flow or args.direct or args.cv:
            ap.error("--k-by-n takes its own databases, and no --flow, --direct, --cv or others")
        if missing(args.k_by_n, "ensemble_shift.py"):
            return 2
        return 0 if k_table(args.k_by_n, args.block_strain) else 1
    if not args.databases:
        ap.error("give constant-pressure databases (or --k-by-n DB...)")
    if not args.flow or not args.direct:
        ap.error("--flow and --direct are needed with constant-pressure databases")
    if missing([args.flow, args.direct] + args.databases + args.cv, "ensemble_shift.py"):
        return 2

    curves = read_flow_curves(args.flow)
    direct = {}
    with open(args.direct) as f:
        for r in csv.DictReader(f):
            direct[(float(r["pi_target"]), float(r["gamma"]))] = r

    found = 0
    print("Ensemble shift: <nu> at constant pressure minus the constant-volume nu of the same mean Pi")
    print("(bench/ensemble_shift.py), against the direct-minus-inverted nu of the report")
    print("(linear-direct.csv). CP side: from the run's own nu samples, with L' and L'' of the cubic")
    print("at its nu (and, as a range, with the neighbouring secants and no curvature). CV side:")
    print("K/L' (1 - L''/L'^2), K = ln<Pi> - <ln Pi> of constant-volume runs at the same Gamma.")
    print("%9s %9s %9s %9s %7s %8s %11s %20s %22s" % (
        "Pi*", "Gamma", "nu", "std nu", "L'", "L''", "CP side", "secants, L''=0",
        "observed"))
    for db in args.databases:
        rows = done_tasks(db, "SELECT pi_target, gamma, equilibrate_strain, run_file, dt FROM tasks "
                          "WHERE ensemble = 'constant-pressure' AND status = 'done' "
                          "ORDER BY pi_target, gamma")
        runs_dir = os.path.splitext(db)[0] + ".runs"
        for pi_target, gamma, equilibrate, run_file, dt in rows:
            path = os.path.join(runs_dir, run_file)
            if not os.path.isfile(path):
                print("%9.3g %9.3g  (run file %s gone: skipped)" % (pi_target, gamma, run_file))
                continue
            with tempfile.TemporaryDirectory() as work:
                samples, _ = production_series(path, "nu", equilibrate, gamma * dt, work)
            if len(samples) < 100:
                print("%9.3g %9.3g  (fewer than 100 production samples: skipped)" % (
                    pi_target, gamma))
                continue
            found += 1
            mean = sum(samples) / len(samples)
            std = math.sqrt(sum((v - mean) ** 2 for v in samples) / len(samples))
            key = min(curves, key=lambda g: abs(math.log(g / gamma)))
            points = sorted(curves[key])
            if abs(math.log(key / gamma)) > 1e-6 or len(points) < 2:
                print("%9.3g %9.3g  (no constant-volume curve at this Gamma: skipped)" % (
                    pi_target, gamma))
                continue
            x = [p[0] for p in points]
            y = [math.log(p[1]) for p in points]
            delta, d = monotone_cubic(x, y)
            j, slope, curvature = cubic_slopes(x, y, d, mean)
            secants = delta[max(0, j - 1):j + 2]
            try:
                predicted = shift(samples, mean, slope, curvature)
                span = [shift(samples, mean, s, 0.0) for s in (min(secants), max(secants))]
            except ValueError as e:
                print("%9.3g %9.3g  (%s: skipped)" % (pi_target, gamma, e))
                continue
            rec = direct.get((pi_target, gamma))
            observed = "-"
            if rec and rec["inverted_nu"]:
                diff = float(rec["nu"]) - float(rec["inverted_nu"])
                err = math.hypot(float(rec["nu_err"]), float(rec["inverted_nu_err"]))
                observed = "%.2e +- %.2e" % (diff, err)
            print("%9.3g %9.3g %9.5f %9.2e %7.0f %8.0f %11.2e %9.2e..%.2e %22s" % (
                pi_target, gamma, mean, std, slope, curvature, predicted, span[0], span[1],
                observed))
            for line in cv_estimates(args.cv, gamma, slope, curvature, barostat_strain(path),
                                     mean):
                print(line)
    if not found:
        print("ensemble_shift.py: no run file found; rerun a constant-pressure task to make one",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
