#!/usr/bin/env bash
# jamsweep LAMMPS speed benchmark (one core, serial lmp, no mpirun).
#
#   bench/lammps/bench.sh [n] [steps]        defaults: n=1728 steps=20000
#   e.g. bench.sh 6912 20000    (n = 432, 1728, 6912, 27648, ...; multiple of 4)
#
# Model/state: nu=0.64, Gamma=1e-3, eta=1, dt=0.05, prepared as in in.prep and
# pre-sheared to strain 0.5, then `steps` timed steps.  Prints
#   lammps particle_steps_per_s <n*steps/LoopTime>
# on stdout (details on stderr).  Set KEEP=dir to keep the LAMMPS log,
# LMP=/path/to/lmp to choose the executable.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
n="${1:-1728}"
steps="${2:-20000}"
lmp="${LMP:-lmp}"
if ! command -v "$lmp" >/dev/null 2>&1; then
  echo "bench.sh: error: LAMMPS executable '$lmp' not found on PATH" >&2
  exit 1
fi
tmp="$(mktemp -d "${TMPDIR:-/tmp}/jamsweep_bench_XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1
start=$(date +%s.%N)
if ! (cd "$tmp" && "$lmp" -nocite -screen none -log log.lammps -in "$here/in.bench" \
        -var libdir "$here" -var n "$n" -var steps "$steps"); then
  echo "bench.sh: error: lmp failed: $(grep -m1 '^ERROR' "$tmp/log.lammps" 2>/dev/null || tail -n1 "$tmp/log.lammps" 2>/dev/null)" >&2
  exit 1
fi
end=$(date +%s.%N)
if [ -n "${KEEP:-}" ]; then mkdir -p "$KEEP"; cp "$tmp/log.lammps" "$KEEP/"; fi
loop=$(grep '^Loop time of' "$tmp/log.lammps" | tail -n1)
# "Loop time of T on P procs for S steps with N atoms"
read -r t p s a < <(echo "$loop" | awk '{print $4, $6, $9, $12}')
if [ "$s" != "$steps" ] || [ "$a" != "$n" ]; then
  echo "bench.sh: error: unexpected timed run: $loop" >&2
  exit 1
fi
pps=$(awk -v n="$a" -v s="$s" -v t="$t" 'BEGIN{printf "%.17g", n*s/t}')
echo "bench.sh: n=$n steps=$s loop_time=${t}s procs=$p total_wall=$(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b-a}')s" >&2
echo "lammps particle_steps_per_s $pps"
