#!/usr/bin/env python3
"""jamsweep against LAMMPS on the same model at a few (nu, Gamma) points.

For each point it runs `jamsweep simulate --json` and `reference.py` (LAMMPS) side by side, one
per core, for each seed (default 1 and 2: a single run is one draw, and Sigma, Pi and T fluctuate
together, so one run can sit 3 combined errors away), averages each code over the seeds (the error
of the average is the larger of the propagated blocking errors and the seeds' scatter), and
prints both codes' Sigma, Pi, T and Z with their errors and the difference in units of the
combined error. The time step is 0.025 by default, not the production 0.05: LAMMPS evaluates the
dashpot with the half-step velocity, an error of first order in dt that shows in the collisional
regime (at nu = 0.62, Gamma = 1e-2 its Sigma is 1.1% lower at dt = 0.05 than at 0.025, while
jamsweep's second-order scheme moves by less than its error bar). LAMMPS's preparation (compression
and relaxation, before shear) runs at --prep-dt, 0.05 by default: it is not compared, and at
dt = 0.025 it took a third of a run's steps. It exits 1 if any |difference| exceeds --max-z combined errors, and 77
(CTest's skip code) when `lmp` is not installed.

  bench/lammps/compare.py --jamsweep build/cli/jamsweep [--law linear|hertz] [--point 0.62:1e-2 ...]
                          [--n 1728] [--seeds 1,2] [--prod-strain 20]

--law hertz compares the Hertz law with a constant dashpot (in.law.hertz maps it onto LAMMPS's
granular hertz model, per pair of particle types).
"""

import argparse
import concurrent.futures
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
KEYS = (("sigma", "Sigma"), ("pi", "Pi"), ("temperature", "T"), ("coordination", "Z"))
# a dilute-ish and a dense point of each law's flow curves
DEFAULT_POINTS = {"linear": ["0.62:1e-2", "0.66:1e-2"], "hertz": ["0.64:1e-2", "0.66:1e-2"]}


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def average(runs):
    """Mean over independent runs, with the error of the mean: the larger of the propagated
    blocking errors and, with two or more runs, the standard error from their scatter (the rule
    of jamsweep's analysis, docs/analysis.md: a single run's blocking error is a lower bound)."""
    n = len(runs)
    out = {"particle_steps_per_s": sum(r["particle_steps_per_s"] for r in runs) / n}
    for key, _ in KEYS:
        mean = sum(r[key] for r in runs) / n
        err = math.sqrt(sum(r[key + "_err"] ** 2 for r in runs)) / n
        if n >= 2:
            scatter = math.sqrt(sum((r[key] - mean) ** 2 for r in runs) / (n - 1) / n)
            err = max(err, scatter)
        out[key], out[key + "_err"] = mean, err
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jamsweep", required=True)
    ap.add_argument("--point", action="append", help="nu:Gamma, repeatable")
    ap.add_argument("--law", choices=("linear", "hertz"), default="linear")
    ap.add_argument("--n", type=int, default=1728)
    ap.add_argument("--equil-strain", type=float, default=2.0)
    ap.add_argument("--prod-strain", type=float, default=20.0)
    ap.add_argument("--max-z", type=float, default=4.0)
    ap.add_argument("--dt", type=float, default=0.025)
    ap.add_argument("--prep-dt", type=float, default=0.05,
                    help="LAMMPS's time step before shear (reference.py --prep-dt)")
    ap.add_argument("--seeds", default="1,2", help="comma-separated seeds, averaged")
    args = ap.parse_args()
    for name in ("dt", "prep_dt", "prod_strain"):
        if not getattr(args, name) > 0:
            ap.error("--%s must be > 0, got %g" % (name.replace("_", "-"), getattr(args, name)))
    if shutil.which(os.environ.get("LMP", "lmp")) is None:
        print("compare.py: lmp (Debian package lammps) is not installed: skipped")
        return 77
    points = args.point or DEFAULT_POINTS[args.law]
    common = ["--law", args.law, "--n", str(args.n), "--equil-strain", str(args.equil_strain),
              "--prod-strain", str(args.prod_strain), "--dt", str(args.dt)]
    seeds = [s.strip() for s in args.seeds.split(",") if s.strip()]
    if not seeds or not all(s.isdigit() and int(s) >= 1 for s in seeds):
        ap.error("--seeds must be a comma-separated list of integers >= 1, got '%s'" % args.seeds)
    worst = 0.0
    print("law %s, seeds %s, N = %d, dt = %g (LAMMPS prepared at %g), production strain %g each"
          % (args.law, ",".join(seeds), args.n, args.dt, args.prep_dt, args.prod_strain))
    print("| nu | Gamma | observable | jamsweep | LAMMPS | difference / combined error |")
    print("|---|---|---|---|---|---|")
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        # Every run is submitted at once, LAMMPS's (about three times longer) first, so that the
        # two workers stay busy to the end; the results are printed point by point.
        theirs = {(point, seed): pool.submit(
                      run_json, [sys.executable, os.path.join(HERE, "reference.py"),
                                 "--nu", point.split(":")[0], "--gamma", point.split(":")[1],
                                 "--seed", seed, "--prep-dt", str(args.prep_dt)] + common)
                  for point in points for seed in seeds}
        ours = {(point, seed): pool.submit(
                    run_json, [args.jamsweep, "simulate", "--nu", point.split(":")[0],
                               "--gamma", point.split(":")[1], "--seed", seed, "--json"] + common)
                for point in points for seed in seeds}
        for point in points:
            nu, gamma = point.split(":")
            a = average([ours[(point, seed)].result() for seed in seeds])
            b = average([theirs[(point, seed)].result() for seed in seeds])
            for key, label in KEYS:
                err = math.hypot(a[key + "_err"], b[key + "_err"])
                z = (a[key] - b[key]) / err if err > 0 else float("inf")
                worst = max(worst, abs(z))
                print("| %s | %s | %s | %.5g ± %.2g | %.5g ± %.2g | %+.2f |"
                      % (nu, gamma, label, a[key], a[key + "_err"], b[key], b[key + "_err"], z))
            print("| %s | %s | particle-steps/s | %.3g | %.3g | |"
                  % (nu, gamma, a["particle_steps_per_s"], b["particle_steps_per_s"]), flush=True)
    print("largest |difference| = %.2f combined errors (limit %.1f)" % (worst, args.max_z))
    return 0 if worst <= args.max_z else 1


if __name__ == "__main__":
    sys.exit(main())
