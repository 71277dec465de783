#!/usr/bin/env bash
# The engine's performance figures, as quoted in the README. On one core, for the paper's system
# (nu = 0.64, Gamma = 1e-3, linear law, eta = 1, dt = 0.05) sheared to a flowing state first:
#  1. jamsweep against LAMMPS at N = 1728, alternating the two codes three times so that both see
#     the same machine load; the best of each and their ratio;
#  2. jamsweep's throughput and peak memory at N = 432, 1728, 6912 and 27648 (linear scaling).
#   bench/run.sh [build-dir]          (LAMMPS part skipped when lmp is not installed)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bench="$build/bench/engine_bench"
[[ -x "$bench" ]] || { echo "bench/run.sh: build first (scripts/build.sh)" >&2; exit 2; }
export OMP_NUM_THREADS=1
pps() { awk '{for (i = 1; i < NF; i++) if ($i == "particle_steps_per_s") print $(i + 1)}'; }

echo "== jamsweep vs LAMMPS, N = 1728, 20000 timed steps, one core"
best_j=0; best_l=0
for rep in 1 2 3; do
  j=$("$bench" --n 1728 --steps 20000 | pps)
  echo "  run $rep: jamsweep $j particle-steps/s"
  best_j=$(awk -v a="$best_j" -v b="$j" 'BEGIN{print (b > a) ? b : a}')
  if command -v lmp >/dev/null 2>&1; then
    l=$(bench/lammps/bench.sh 1728 20000 2>/dev/null | pps)
    echo "  run $rep: LAMMPS   $l particle-steps/s"
    best_l=$(awk -v a="$best_l" -v b="$l" 'BEGIN{print (b > a) ? b : a}')
  fi
done
echo "  best: jamsweep $best_j, LAMMPS $best_l particle-steps/s"
if [[ "$best_l" != 0 ]]; then
  awk -v a="$best_j" -v b="$best_l" 'BEGIN{printf "  ratio jamsweep/LAMMPS = %.2f\n", a / b}'
fi

echo "== jamsweep scaling with N (cost per particle-step should stay flat)"
for n in 432 1728 6912 27648; do
  steps=$((34560000 / n))
  "$bench" --n "$n" --steps "$steps" | sed 's/^/  /'
done
