#!/usr/bin/env bash
# The MPI backend on this machine: one campaign run (1) without MPI on one thread and (2) under
# mpirun with rank 0 as coordinator and two workers of one thread each. Prints each run's wall
# time and sweep efficiency (busy core-s / (worker threads x wall)), the speed-up, and checks that
# every result column of every task is bit for bit the same in the two databases.
#   bench/mpi_vs_thread.sh [build-dir] [production-strain]     (docs/cluster.md quotes it)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
strain=${2:-10}
jamsweep="$build/cli/jamsweep"
[[ -x "$jamsweep" ]] || { echo "bench/mpi_vs_thread.sh: build first (scripts/build.sh)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "bench/mpi_vs_thread.sh: no mpirun (openmpi-bin)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
dir=$(mktemp -d /tmp/jamsweep-mpi-bench.XXXXXX)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.toml" <<TOML
[campaign]
name = "mpi-bench"
[model]
n = 500
[run]
equilibrate_strain = 0.5
production_strain = $strain
seeds = [1, 2]
[grid]
nu = [0.62, 0.64, 0.66]
gamma = [1e-2, 5e-3, 2e-3]
TOML

timed() { # label, log, command...
  local label=$1 log=$2; shift 2
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$log" 2>&1 || { cat "$log" >&2; exit 1; }
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v l="$label" 'BEGIN{printf "%-34s %7.1f s wall (command)\n", l, b - a}'
  tr '\r' '\n' < "$log" | grep 'sweep efficiency' | sed 's/^.*sweep efficiency/  sweep efficiency/'
}
echo "== 18 tasks, N = 500, production strain $strain, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
timed "1 thread, no MPI" "$dir/one.log" "$jamsweep" run "$dir/c.toml" --threads 1 --db "$dir/one.sqlite"
timed "mpirun -n 3: coordinator + 2 x 1" "$dir/mpi.log" \
  mpirun --oversubscribe -n 3 "$jamsweep" run "$dir/c.toml" --mpi --threads 1 --db "$dir/mpi.sqlite"
for f in one mpi; do
  tr '\r' '\n' < "$dir/$f.log" | grep 'sweep efficiency' | sed -E 's/.*x ([0-9.]+) s wall.*/\1/' > "$dir/$f.wall"
done
awk -v a="$(cat "$dir/one.wall")" -v b="$(cat "$dir/mpi.wall")" \
  'BEGIN{printf "speed-up (sweep wall, 1 thread / MPI) %.2f\n", a / b}'
python3 - "$dir/one.sqlite" "$dir/mpi.sqlite" <<'PY'
import sqlite3, struct, sys
def rows(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    cur = db.execute("SELECT t.key, r.* FROM task_results r JOIN tasks t ON t.id = r.task_id")
    names = [d[0] for d in cur.description]
    keep = [i for i, n in enumerate(names) if n not in ("key", "task_id", "recorded_at", "particle_steps_per_s")]
    bits = lambda v: struct.pack("<d", v) if isinstance(v, float) else repr(v)
    return {r[0]: [bits(r[i]) for i in keep] for r in cur}, len(keep)
a, cols = rows(sys.argv[1])
b, _ = rows(sys.argv[2])
same = sum(1 for k in a if b.get(k) == a[k])
print(f"identical task by task: {same} of {len(a)} tasks ({len(b)} under MPI), {cols} result columns each")
sys.exit(0 if same == len(a) == len(b) else 1)
PY
