#!/usr/bin/env bash
# Reproduces the paper with jamsweep (issue 6): runs, or resumes, the campaigns listed below
# (campaigns/paper-linear*.toml, paper-hertz*.toml and constant-pressure.toml, and the N = 500 and
# N = 4000 checks finite-size.toml and finite-size-4000.toml), then snapshots their databases into
# docs/results/ and writes the report there (and the finite-size comparison,
# docs/results/finite-size.txt).
#
# It takes hours on a small machine (the campaign files work out their cost); interrupt it at any
# time and run it again: finished tasks are kept, running ones continue from their checkpoints.
# On a fresh clone the committed snapshots in docs/results/ seed the campaigns' databases, so only
# the tasks that were not finished run again.
#
# Usage: scripts/reproduce-paper.sh [--report-only] [--threads N] [--background]
#   --background  run the unfinished campaigns as one niced jamsweep process in the background
#                 (nohup; log campaigns/logs/reproduce-paper.log), with their databases copied to
#                 docs/results/ every 20 minutes (scripts/snapshot-results.sh), and return; run the
#                 script again with --report-only later for the report. A campaign that is
#                 already running refuses a second process (its lock).
#   --threads N   tasks at once over all the campaigns (default: all cores). One process for all
#                 of them, so that no more than N tasks are in flight: a machine that is lost
#                 loses their partial work (on a fresh clone the checkpoints are gone).
set -euo pipefail
cd "$(dirname "$0")/.."
report_only=0
background=0
threads=
while (($#)); do
  case "$1" in
    --report-only) report_only=1 ;;
    --threads) threads="$2"; shift ;;
    --background) background=1 ;;
    *) echo "reproduce-paper: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
scripts/build.sh
j=build/cli/jamsweep
# The *-topup<k> campaigns are `jamsweep topup` files: more seeds where the runs so far left Sigma
# or Pi above 3% (their headers say from which results they were planned).
campaigns=(paper-linear paper-linear-seed2 paper-linear-topup1 paper-linear-topup2
  paper-linear-topup3 paper-linear-topup4 paper-linear-topup5 paper-hertz
  paper-hertz-seed2 paper-hertz-topup1 paper-hertz-topup2 constant-pressure)
# Checks that run and are snapshotted with them but stay out of the paper's report (another N):
# bench/finite_size.py sets finite-size (N = 500) and finite-size-4000 (N = 4000) against the
# paper-linear* runs (N = 1728).
checks=(finite-size finite-size-4000)
all=("${campaigns[@]}" "${checks[@]}")
for c in "${all[@]}"; do
  db="campaigns/$c.sqlite"
  if [[ ! -e "$db" && -e "docs/results/$c.sqlite" ]]; then
    echo "reproduce-paper: seeding $db from docs/results/$c.sqlite" >&2
    cp "docs/results/$c.sqlite" "$db"
  fi
  # The log goes on from the committed one, so the snapshot's copy keeps the whole history.
  if [[ ! -e "campaigns/logs/$c.log" && -e "docs/results/logs/$c.log" ]]; then
    mkdir -p campaigns/logs
    cp "docs/results/logs/$c.log" "campaigns/logs/$c.log"
  fi
done
if [[ ! -e campaigns/logs/reproduce-paper.log && -e docs/results/logs/reproduce-paper.log ]]; then
  mkdir -p campaigns/logs
  cp docs/results/logs/reproduce-paper.log campaigns/logs/reproduce-paper.log
fi
threads=${threads:-$(nproc)}
# Every campaign, in the order above (among tasks of equal cost the first named starts first:
# paper-linear's first seeds before the top-ups' extra ones); a finished one adds nothing, but a
# file extended since its last run gets its new tasks. One that another process is running holds
# its lock, which would refuse the whole run: it is left to that process.
open=()
for c in "${all[@]}"; do
  ((report_only == 0)) || break
  if [[ -e "campaigns/$c.sqlite.lock" ]] && ! flock -n "campaigns/$c.sqlite.lock" true; then
    echo "reproduce-paper: $c is running in another process; left to it" >&2
    continue
  fi
  open+=("$c.toml")
done
if ((background == 1)); then
  mkdir -p campaigns/logs
  if ((${#open[@]} == 0)); then
    echo "reproduce-paper: every campaign is running in another process" >&2
    exit 0
  fi
  bin="$(pwd)/campaigns/logs/jamsweep-$(git rev-parse --short HEAD 2>/dev/null || echo build)"
  cp "$j" "$bin" # a rebuild must not replace the binary under running campaigns
  # Copies of earlier builds that no process runs any more go (2 MB each).
  for old in campaigns/logs/jamsweep-*; do
    [[ "$(pwd)/$old" == "$bin" ]] && continue
    pgrep -f -- "$(pwd)/$old " > /dev/null || rm -f -- "$old"
  done
  log=campaigns/logs/reproduce-paper.log
  echo "=== $(date -u +%Y-%m-%dT%H:%M:%SZ) run with $bin --threads $threads: ${open[*]}" >> "$log"
  # Every descriptor of the background process, the subshell's included, goes to the log or to
  # /dev/null: one left on the caller's stdout would keep `... | tail` or an ssh session open
  # until the campaigns end. setsid: a signal to the caller's process group (a job runner that
  # kills the group when its command ends) must not stop the campaign. (A non-interactive bash:
  # the subshell leads no process group, so setsid does not fork and $! is the campaign.)
  (cd campaigns && exec setsid nohup nice -n 15 "$bin" run "${open[@]}" --threads "$threads" \
    --order shortest-first) >> "$log" 2>&1 < /dev/null &
  pid=$!
  # A new session is a scheduling group of its own where the kernel groups by session
  # (sched_autogroup): nice then ranks threads only inside the group, and the group must be niced
  # too, or the campaign takes half the machine from everything else.
  # Only once setsid has run (the process leads its session), or it would nice the caller's group.
  for _ in $(seq 50); do
    [[ "$(ps -o sid= -p "$pid" 2> /dev/null | tr -d ' ')" == "$pid" ]] && break
    sleep 0.1
  done
  if [[ "$(ps -o sid= -p "$pid" 2> /dev/null | tr -d ' ')" == "$pid" && -w /proc/$pid/autogroup ]]; then
    echo 15 > "/proc/$pid/autogroup" 2> /dev/null || true
  fi
  echo "reproduce-paper: started ${open[*]} as process $pid (log $log; stop it with kill -TERM $pid)" >&2
  # The databases go to docs/results/ every 20 minutes while it runs (and once when it ends): a
  # machine lost before the next --report-only still leaves them in the working tree.
  setsid nohup scripts/snapshot-results.sh --every 1200 --while "$pid" "${all[@]}" \
    >> campaigns/logs/snapshots.txt 2>&1 < /dev/null &
  echo "reproduce-paper: snapshots into docs/results/ every 20 min (campaigns/logs/snapshots.txt)" >&2
  exit 0
fi
if ((report_only == 0 && ${#open[@]} > 0)); then
  # Cheapest tasks first: an interrupted run still leaves a whole grid's fast end to analyse.
  (cd campaigns && "../$j" run "${open[@]}" --threads "$threads" --order shortest-first)
fi
scripts/snapshot-results.sh "${all[@]}" >&2
dbs=()
for c in "${all[@]}"; do
  [[ -e "docs/results/$c.sqlite" ]] || continue
  "$j" query "docs/results/$c.sqlite" --format csv > "docs/results/$c-results.csv"
  [[ " ${checks[*]} " == *" $c "* ]] || dbs+=("docs/results/$c.sqlite")
done
done_count=0
for db in "${dbs[@]}"; do
  done_count=$((done_count + $(sqlite3 "$db" "SELECT count(*) FROM task_results")))
done
if ((done_count == 0)); then
  echo "reproduce-paper: no finished results yet; the report is written once there are some" >&2
  exit 0
fi
"$j" report "${dbs[@]}" --out docs/results
# The README's table of the paper against jamsweep is the report's, copied (a ctest checks it).
python3 scripts/readme-table.py --write
# The inversion's interpolation checked by leaving grid nodes out (reads the report's CSVs).
if [[ -e docs/results/linear-direct.csv ]]; then
  loo=(bench/inversion_leave_one_out.py --flow docs/results/linear-flow-curves.csv
    --direct docs/results/linear-direct.csv)
  { echo "# ${loo[*]}"; "${loo[@]}"; } > docs/results/inversion-leave-one-out.txt.tmp
  mv docs/results/inversion-leave-one-out.txt.tmp docs/results/inversion-leave-one-out.txt
fi
# One section per pair of particle numbers that has a point finished at both.
linear=(docs/results/paper-linear*.sqlite)
: > docs/results/finite-size.txt.tmp
for pair in "500 1728 finite-size" "1728 4000 finite-size-4000"; do
  read -r small large db <<< "$pair"
  [[ -e "docs/results/$db.sqlite" ]] || continue
  if bench/finite_size.py --jamsweep "$j" --small "$small" --large "$large" \
    "docs/results/$db.sqlite" "${linear[@]}" > docs/results/finite-size.part; then
    [[ -s docs/results/finite-size.txt.tmp ]] && echo >> docs/results/finite-size.txt.tmp
    cat docs/results/finite-size.part >> docs/results/finite-size.txt.tmp
  else
    echo "reproduce-paper: no point of $db is finished at both N = $small and $large yet" >&2
  fi
  rm -f docs/results/finite-size.part
done
if [[ -s docs/results/finite-size.txt.tmp ]]; then
  mv docs/results/finite-size.txt.tmp docs/results/finite-size.txt
else
  rm -f docs/results/finite-size.txt.tmp
fi
