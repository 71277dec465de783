#!/usr/bin/env bash
# Time-step convergence study behind the default dt (docs/timestep.md). For each law and dt it runs
# `jamsweep simulate` at nu = 0.64, Gamma = 1e-2 over several seeds and prints the averages, and
# the energy-balance ratio dissipation / (Sigma Gamma), which is 1 for the exact dynamics.
#   bench/timestep_convergence.sh [build-dir]
set -euo pipefail
build=${1:-build}
jam="$build/cli/jamsweep"
[[ -x "$jam" ]] || { echo "timestep_convergence: build first (scripts/build.sh)" >&2; exit 2; }
printf "| law | dt | Sigma | Pi | T | dissipation/(Sigma Gamma) |\n|---|---|---|---|---|---|\n"
for law in linear hertz; do
  for dt in 0.1 0.05 0.025 0.0125; do
    for seed in 1 2 3; do
      "$jam" simulate --law "$law" --nu 0.64 --gamma 1e-2 --dt "$dt" --seed "$seed" --prod-strain 10 --json
    done | python3 -c "
import sys, json, math
rows = [json.loads(l) for l in sys.stdin]
def comb(key):
    m = sum(r[key] for r in rows) / len(rows)
    e = math.sqrt(sum(r[key + '_err'] ** 2 for r in rows)) / len(rows)
    return m, e
s, se = comb('sigma'); p, pe = comb('pi'); t, te = comb('temperature')
ratio = sum(r['dissipation'] / (r['sigma'] * r['gamma']) for r in rows) / len(rows)
print('| $law | $dt | %.4e ± %.1e | %.4e ± %.1e | %.4e ± %.1e | %.4f |' % (s, se, p, pe, t, te, ratio))
"
  done
done
