#!/usr/bin/env python3
"""Independent LAMMPS reference for jamsweep's sheared frictionless spheres.

Runs ``lmp -in in.shear`` in a temporary directory, reads the production
time series (step, strain, Sigma, Pi, T, Z) and prints ONE JSON object:

  sigma, sigma_err, pi, pi_err, temperature, temperature_err,
  coordination, coordination_err, strain, steps, wall_s, particle_steps_per_s

* means are plain time averages over all production samples;
* *_err are standard errors of the mean from Flyvbjerg-Petersen blocking:
  the series is repeatedly halved by averaging neighbouring pairs, the naive
  standard error sqrt(c0/(m-1)) is computed at every level that still has
  >= 32 blocks, and the MAXIMUM over those levels is reported (conservative;
  if the correlation time exceeds ~1/32 of the production run the plateau is
  not reached and the error is still an underestimate -- the blocking table on
  stderr shows whether it plateaued: "NOT-PLATEAUED" is printed when the last
  level exceeds the previous one by more than its own uncertainty
  se/sqrt(2(m-1)); then run a longer --prod-strain);
* strain / steps refer to the production run only (strain = gamma*dt*steps);
* wall_s is LAMMPS's "Loop time" of the production run (it includes the cost
  of sampling the observables every sample_every steps);
  particle_steps_per_s = n*steps/wall_s.

Diagnostics (parameters, box size, blocking tables, sanity checks) go to
stderr; stdout carries only the JSON object.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
MIN_BLOCKS = 32
TARGET_SAMPLES = 4000  # default sample_every aims for ~4000 (>= 2000) samples
DIAMETERS = (0.7, 0.8, 0.9, 1.0)


def die(msg):
    print("reference.py: error: " + msg, file=sys.stderr)
    sys.exit(1)


def blocking(x, min_blocks=MIN_BLOCKS):
    """Flyvbjerg-Petersen blocking.  Returns (mean, err, table) where table is
    a list of (level, n_blocks, se, se_uncertainty) and err = max se."""
    n = len(x)
    if n < 2:
        return (x[0] if x else float("nan")), float("nan"), []
    mean = math.fsum(x) / n
    data = list(x)
    table = []
    level = 0
    while len(data) >= min_blocks:
        m = len(data)
        mu = math.fsum(data) / m
        c0 = math.fsum((d - mu) ** 2 for d in data) / m
        se = math.sqrt(c0 / (m - 1))
        table.append((level, m, se, se / math.sqrt(2.0 * (m - 1))))
        data = [0.5 * (data[2 * i] + data[2 * i + 1]) for i in range(m // 2)]
        level += 1
    if not table:  # fewer samples than MIN_BLOCKS: naive estimate
        mu = mean
        c0 = math.fsum((d - mu) ** 2 for d in x) / n
        table.append((0, n, math.sqrt(c0 / (n - 1)), float("nan")))
    err = max(t[2] for t in table)
    return mean, err, table


def parse_series(path):
    rows = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return rows


LOOP_RE = re.compile(
    r"^Loop time of\s+(\S+)\s+on\s+(\d+)\s+procs\s+for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms")


def parse_loops(log_path):
    loops = []
    with open(log_path) as fh:
        for line in fh:
            m = LOOP_RE.match(line)
            if m:
                loops.append((float(m.group(1)), int(m.group(2)),
                              int(m.group(3)), int(m.group(4))))
    return loops


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nu", type=float, required=True, help="volume fraction")
    ap.add_argument("--gamma", type=float, required=True, help="shear rate")
    ap.add_argument("--n", type=int, default=1728, help="particles (multiple of 4)")
    ap.add_argument("--eta", type=float, default=1.0, help="normal damping eta")
    ap.add_argument("--law", choices=("linear", "hertz"), default="linear",
                    help="contact law: linear spring (gran/hooke) or Hertz with a constant "
                         "dashpot (granular hertz, damping velocity; in.law.hertz)")
    ap.add_argument("--dt", type=float, default=0.05)
    ap.add_argument("--prep-dt", type=float, default=0.05,
                    help="time step of the compression and relaxation before shear (default "
                         "0.05: the preparation is not compared, and it took a third of a run's "
                         "steps at dt = 0.025)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--equil-strain", type=float, default=2.0)
    ap.add_argument("--prod-strain", type=float, default=5.0)
    ap.add_argument("--sample-every", type=int, default=0,
                    help="steps between samples (default: ~%d samples)" % TARGET_SAMPLES)
    ap.add_argument("--limit-damping", action="store_true",
                    help="clamp the normal force to be repulsive (NOT the jamsweep model)")
    ap.add_argument("--keep", metavar="DIR", default=None,
                    help="copy log.lammps and series.dat into DIR")
    ap.add_argument("--lmp", default=os.environ.get("LMP", "lmp"),
                    help="LAMMPS executable (default: $LMP or lmp)")
    a = ap.parse_args()

    lmp = shutil.which(a.lmp)
    if lmp is None:
        die("LAMMPS executable '%s' not found on PATH" % a.lmp)
    if a.n <= 0 or a.n % 4:
        die("--n must be a positive multiple of 4")
    if a.limit_damping and a.law != "linear":
        die("--limit-damping is for --law linear only")
    if a.gamma <= 0 or a.dt <= 0 or a.prep_dt <= 0 or a.seed < 1:
        die("--gamma, --dt and --prep-dt must be > 0 and --seed >= 1")

    nprod = int(round(a.prod_strain / (a.gamma * a.dt)))
    neq = int(round(a.equil_strain / (a.gamma * a.dt)))
    every = a.sample_every if a.sample_every > 0 else max(1, nprod // TARGET_SAMPLES)
    if nprod // every < 2000:
        print("reference.py: warning: only %d samples" % (nprod // every), file=sys.stderr)

    vp = (a.n // 4) * sum(math.pi * d ** 3 / 6.0 for d in DIAMETERS)
    L = (vp / a.nu) ** (1.0 / 3.0)

    lvars = {
        "libdir": HERE, "n": a.n, "nu": repr(a.nu), "gamma": repr(a.gamma),
        "eta": repr(a.eta), "dt": repr(a.dt), "prep_dt": repr(a.prep_dt), "seed": a.seed,
        "equil_strain": repr(a.equil_strain), "prod_strain": repr(a.prod_strain),
        "sample_every": every, "out": "series.dat",
        "limit_damping": 1 if a.limit_damping else 0, "law": a.law,
    }
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with tempfile.TemporaryDirectory(prefix="jamsweep_lmp_") as tmp:
        cmd = [lmp, "-in", os.path.join(HERE, "in.shear"), "-log", "log.lammps",
               "-screen", "none", "-nocite"]
        for k, v in lvars.items():
            cmd += ["-var", k, str(v)]
        print("reference.py: running: " + " ".join(cmd), file=sys.stderr)
        t0 = time.time()
        proc = subprocess.run(cmd, cwd=tmp, env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True)
        total_wall = time.time() - t0
        log_path = os.path.join(tmp, "log.lammps")
        series_path = os.path.join(tmp, "series.dat")
        if a.keep:
            os.makedirs(a.keep, exist_ok=True)
            for f in (log_path, series_path):
                if os.path.exists(f):
                    shutil.copy(f, a.keep)
        if proc.returncode != 0 or not os.path.exists(series_path):
            tail = ""
            if os.path.exists(log_path):
                with open(log_path) as fh:
                    lines = [l.strip() for l in fh if l.strip()]
                err = [l for l in lines if l.startswith("ERROR")]
                tail = (err or lines[-1:] or [""])[-1]
            die("lmp failed (rc=%d): %s" % (proc.returncode, tail or proc.stdout.strip()[-300:]))
        rows = parse_series(series_path)
        loops = parse_loops(log_path)

    if not loops:
        die("no 'Loop time' line in LAMMPS log")
    wall, nprocs, steps, natoms = loops[-1]
    if steps != nprod or natoms != a.n:
        die("unexpected production run: %d steps, %d atoms" % (steps, natoms))
    # drop the setup-time sample at the first production step (it is
    # evaluated with full-step velocities, unlike all the in-run samples)
    first_step = neq
    rows = [r for r in rows if int(round(r[0])) > first_step]
    if len(rows) < 2:
        die("too few samples (%d)" % len(rows))

    names = ["sigma", "pi", "temperature", "coordination"]
    out = {}
    print("reference.py: n=%d nu=%r gamma=%r eta=%r dt=%r seed=%d L=%r neq=%d nprod=%d "
          "sample_every=%d samples=%d" % (a.n, a.nu, a.gamma, a.eta, a.dt, a.seed, L,
                                          neq, nprod, every, len(rows)), file=sys.stderr)
    for col, name in zip((2, 3, 4, 5), names):
        mean, err, table = blocking([r[col] for r in rows])
        out[name] = mean
        out[name + "_err"] = err
        tab = " ".join("%d:%.3g" % (m, se) for (_, m, se, _) in table)
        # plateau test: the last level should not exceed the previous one by
        # more than its own statistical uncertainty se/sqrt(2(m-1))
        plateau = len(table) >= 2 and (table[-1][2] - table[-2][2]) <= table[-1][3]
        print("reference.py: blocking %-12s mean=%.6g err=%.3g %s [nblocks:se] %s"
              % (name, mean, err, "plateau" if plateau else "NOT-PLATEAUED(err is a lower bound)",
                 tab), file=sys.stderr)
    out["strain"] = a.gamma * a.dt * steps
    out["steps"] = steps
    out["wall_s"] = wall
    out["particle_steps_per_s"] = a.n * steps / wall if wall > 0 else float("nan")

    # sanity checks (stderr only)
    gl2 = (a.gamma * L) ** 2
    print("reference.py: checks: Sigma>0: %s  Pi>0: %s  T/(gamma*L)^2 = %.3g  "
          "mu=Sigma/Pi = %.4g  total lmp wall %.1f s (procs=%d)"
          % (out["sigma"] > 0, out["pi"] > 0, out["temperature"] / gl2,
             out["sigma"] / out["pi"] if out["pi"] else float("nan"), total_wall, nprocs),
          file=sys.stderr)

    keys = ["sigma", "sigma_err", "pi", "pi_err", "temperature", "temperature_err",
            "coordination", "coordination_err", "strain", "steps", "wall_s",
            "particle_steps_per_s"]
    print(json.dumps({k: out[k] for k in keys}))


if __name__ == "__main__":
    main()
