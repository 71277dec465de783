#!/usr/bin/env python3
"""bench/ensemble_shift.py on real run files: tiny campaigns run by jamsweep, then the script's
database and run-file plumbing (production samples, K per (nu, Gamma, N), the skipped runs, the
constant-volume estimate) held to the engine's own means in the database and to an independent
binary read of the same files.

  ensemble_shift_runs_test.py --jamsweep build/cli/jamsweep
"""
import argparse
import contextlib
import io
import math
import os
import sqlite3
import struct
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_module import load  # noqa: E402

es = load("ensemble_shift")
JAMSWEEP = None
GAMMA, DT, EQUIL, PROD = 1e-2, 0.05, 0.5, 2.0

CAMPAIGN = """
[campaign]
name = "{name}"
[model]
law = "linear"
n = {n}
eta = 1.0
[run]
{ensemble}
dt = {dt}
equilibrate_strain = {equil}
production_strain = {prod}
seeds = {seeds}
[grid]
{grid}
gamma = [{gamma}]
"""


def write_campaign(work, name, n, seeds, grid, ensemble=""):
    path = os.path.join(work, name + ".toml")
    with open(path, "w") as f:
        f.write(CAMPAIGN.format(name=name, n=n, seeds=seeds, grid=grid, ensemble=ensemble, dt=DT,
                                equil=EQUIL, prod=PROD, gamma=GAMMA))
    return path


def binary(path, dataset, fmt):
    """A dataset of the run file through h5dump's raw little-endian output, not its text."""
    with tempfile.NamedTemporaryFile(suffix=".bin") as out:
        subprocess.run(["h5dump", "-d", dataset, "-b", "LE", "-o", out.name, path], check=True,
                       stdout=subprocess.DEVNULL)
        with open(out.name, "rb") as f:
            data = f.read()
    size = struct.calcsize("<" + fmt)
    return [v[0] for v in struct.iter_unpack("<" + fmt, data[:len(data) // size * size])]


def attribute(path, name):
    out = subprocess.run(["h5dump", "-a", name, path], capture_output=True, text=True,
                         check=True).stdout
    return int(next(line.split(":", 1)[1] for line in out.splitlines()
                    if line.strip().startswith("(0):")))


def engine_production(path, name):
    """The production samples as the engine counts them, from the campaign's own Gamma and dt:
    the steps after ceil(E / (Gamma dt) - 1e-9)."""
    steps = binary(path, "/observables/strain/step", "Q")
    values = binary(path, "/observables/%s/value" % name, "d")
    last = math.ceil(EQUIL / (GAMMA * DT) - 1e-9)
    return [v for v, s in zip(values, steps) if s > last]


def rows(db, query):
    con = sqlite3.connect(db)
    try:
        return con.execute(query).fetchall()
    finally:
        con.close()


class EnsembleShiftOnRunFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        work = cls.tmp.name
        grid = "nu = [0.6]"
        files = [write_campaign(work, "small", 64, "[1, 2]", grid),
                 write_campaign(work, "large", 128, "[1]", grid),
                 write_campaign(work, "cp", 64, "[1]", "pi = [2e-3]",
                                'ensemble = "constant-pressure"\ninitial_nu = 0.6')]
        subprocess.run([JAMSWEEP, "run", "--threads", "2"] + files, check=True,
                       stdout=subprocess.DEVNULL)
        cls.small, cls.large, cls.cp = (os.path.join(work, n + ".sqlite")
                                        for n in ("small", "large", "cp"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def runs(self, db, extra=""):
        return rows(db, "SELECT t.run_file, r.pi, r.nu FROM tasks t JOIN task_results r ON "
                    "r.task_id = t.id WHERE t.status = 'done' " + extra + " ORDER BY t.seed")

    def test_production_samples_are_those_of_the_engines_means(self):
        for db, column in ((self.small, 1), (self.large, 1), (self.cp, 2)):
            name = "pi" if column == 1 else "nu"
            for rec in self.runs(db):
                path = os.path.join(os.path.splitext(db)[0] + ".runs", rec[0])
                with tempfile.TemporaryDirectory() as work:
                    values, strain = es.production_series(path, name, EQUIL, GAMMA * DT, work)
                # The same samples as the independent read, and so the engine's mean of them.
                self.assertEqual(values, engine_production(path, name))
                self.assertEqual(len(values), round(PROD / (GAMMA * DT)) // attribute(
                    path, "/parameters/sample_interval"))
                self.assertGreater(strain[0], EQUIL)
                self.assertAlmostEqual(sum(values) / len(values) / rec[column], 1.0, delta=1e-12)

    def test_k_per_point_and_n_and_the_ratio_between_them(self):
        groups, skipped = es.k_groups([self.small, self.large], 0.0)
        self.assertEqual(skipped, 0)
        self.assertEqual(sorted(groups), [(0.6, GAMMA, 64), (0.6, GAMMA, 128)])
        self.assertEqual(len(groups[(0.6, GAMMA, 64)]), 2)
        # Blocks of one sample: K of the samples, ln of the database's mean minus the mean log.
        expected = []
        for rec in self.runs(self.small):
            pi = engine_production(os.path.join(os.path.splitext(self.small)[0] + ".runs", rec[0]),
                                   "pi")
            expected.append(math.log(rec[1]) - sum(math.log(p) for p in pi) / len(pi))
        for got, want in zip(sorted(groups[(0.6, GAMMA, 64)]), sorted(expected)):
            self.assertAlmostEqual(got, want, delta=1e-12)
            self.assertGreater(got, 0.0)  # Jensen: Pi fluctuates
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertTrue(es.k_table([self.small, self.large], 0.0))
        k_small = sum(groups[(0.6, GAMMA, 64)]) / 2  # the printed mean, from the same numbers
        k_large = groups[(0.6, GAMMA, 128)][0]
        self.assertIn("K(N=64)/K(N=128) = %.2f +- nan (N ratio 2.00)" % (k_small / k_large),
                      out.getvalue())
        # Blocks of 0.1 strain tile the run exactly; Jensen within each block makes each run's K
        # no larger than over single samples (the same database order, so seed by seed).
        longer, _ = es.k_groups([self.small], 0.1)
        for block, single in zip(longer[(0.6, GAMMA, 64)], groups[(0.6, GAMMA, 64)]):
            self.assertLess(block, single)

    def test_a_run_whose_file_is_gone_is_counted_and_skipped(self):
        with tempfile.TemporaryDirectory() as work:
            db = os.path.join(work, "copy.sqlite")
            with contextlib.closing(sqlite3.connect(self.large)) as src, \
                    contextlib.closing(sqlite3.connect(db)) as dst:
                src.backup(dst)
            os.mkdir(os.path.join(work, "copy.runs"))  # no run file in it
            groups, skipped = es.k_groups([self.small, db], 0.0)
            self.assertEqual((sorted(groups), skipped), ([(0.6, GAMMA, 64)], 1))
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                self.assertFalse(es.k_table([db], 0.0))
            self.assertIn("no constant-volume run file found (1 finished runs have none)",
                          err.getvalue())

    def test_the_constant_volume_estimate_is_k_over_the_slope_with_its_curvature(self):
        slope, curvature, tau, nu_cp = 50.0, 400.0, 0.5, 0.6
        lines = es.cv_estimates([self.small], GAMMA, slope, curvature, tau, nu_cp)
        self.assertEqual(len(lines), 2)  # one per seed
        block = tau / (slope * nu_cp)
        groups, _ = es.k_groups([self.small], block)
        # One line per run with its K over the barostat's blocks and the second-order shift.
        expected = sorted("K = %.3f over blocks of strain %.2g, shift %.2e" % (
            k, block, k / slope * (1 - curvature / slope ** 2))
            for k in groups[(0.6, GAMMA, 64)])
        self.assertEqual(sorted(line.split("): ", 1)[1] for line in lines), expected)
        self.assertEqual(es.cv_estimates([self.small], 2 * GAMMA, slope, curvature, tau, nu_cp),
                         [])
        self.assertEqual(es.cv_estimates([self.cp], GAMMA, slope, curvature, tau, nu_cp), [])


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--jamsweep", required=True)
    args, rest = ap.parse_known_args()
    JAMSWEEP = os.path.abspath(args.jamsweep)
    result = unittest.main(argv=[sys.argv[0]] + rest, exit=False).result
    sys.exit(0 if result.wasSuccessful() else 1)
