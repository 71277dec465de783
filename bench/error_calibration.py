#!/usr/bin/env python3
"""Are the blocking error bars honest? Runs one state point with K seeds and compares, for each
observable, the scatter of the K means (their standard deviation, which needs no model of the
correlations) with the error bar each run reports (the root mean square of the K errors).

A ratio scatter / error of 1 is an honest error bar; above 1 the error bars are optimistic. With K
runs the ratio itself is uncertain by about ratio / sqrt(2(K - 1)), printed beside it (the scatter
of the RMS error itself is smaller and left out).

  bench/error_calibration.py [--jamsweep build/cli/jamsweep] [--seeds 16] [--jobs 2]
                             [simulate options, e.g. --nu 0.64 --gamma 1e-3 --prod-strain 10]
"""
import argparse
import concurrent.futures
import json
import math
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jamsweep", default="build/cli/jamsweep")
    ap.add_argument("--seeds", type=int, default=16)
    ap.add_argument("--jobs", type=int, default=2)
    args, simulate = ap.parse_known_args()
    if args.seeds < 3:
        sys.exit("error_calibration: --seeds must be at least 3")

    def run(seed):
        cmd = [args.jamsweep, "simulate", *simulate, "--seed", str(seed), "--json"]
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(f"seed {seed}: {out.stderr.strip() or out.stdout.strip()}")
        return json.loads(out.stdout)

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        runs = list(pool.map(run, range(1, args.seeds + 1)))
    k = len(runs)
    print(f"{k} seeds of: jamsweep simulate {' '.join(simulate)}")
    print(f"{'observable':12s} {'mean':>12s} {'scatter SD':>11s} {'RMS error':>11s} "
          f"{'ratio':>6s} {'± (from K)':>10s}")
    for name in ("sigma", "pi", "temperature", "coordination"):
        means = [r[name] for r in runs]
        errors = [r[name + "_err"] for r in runs]
        mean = sum(means) / k
        sd = math.sqrt(sum((m - mean) ** 2 for m in means) / (k - 1))
        rms = math.sqrt(sum(e * e for e in errors) / k)
        ratio = sd / rms
        print(f"{name:12s} {mean:12.5g} {sd:11.3g} {rms:11.3g} {ratio:6.2f} "
              f"{ratio / math.sqrt(2 * (k - 1)):10.2f}")


if __name__ == "__main__":
    main()
