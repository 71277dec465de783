#!/usr/bin/env bash
# Copies the campaigns' databases and logs into docs/results/: each database through SQLite's
# backup API (a consistent copy even while a campaign writes it), in rollback-journal mode (it
# reads without -wal/-shm files beside it), and every file replaced whole (a temporary copy renamed
# over the old one), so that a snapshot cut short leaves the previous one intact.
#
# Usage: scripts/snapshot-results.sh [--every SECONDS --while PID] CAMPAIGN...
#   CAMPAIGN      a name: campaigns/CAMPAIGN.sqlite is copied to docs/results/CAMPAIGN.sqlite
#   --every S     repeat every S seconds while process PID runs, and once more after it ends: a
#                 machine or session lost mid-campaign then still leaves recent results in the
#                 working tree (reproduce-paper.sh --background starts it so)
set -euo pipefail
cd "$(dirname "$0")/.."
every=0
pid=
names=()
while (($#)); do
  case "$1" in
    --every) every="$2"; shift ;;
    --while) pid="$2"; shift ;;
    -*) echo "snapshot-results: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1") ;;
  esac
  shift
done
if ((every > 0)) && [[ -z "$pid" ]]; then
  echo "snapshot-results: --every needs --while PID" >&2
  exit 2
fi

snapshot() {
  mkdir -p docs/results/logs
  local c tmp
  for c in "${names[@]}"; do
    [[ -e "campaigns/$c.sqlite" ]] || continue
    tmp="docs/results/.$c.sqlite.tmp"
    rm -f "$tmp"
    sqlite3 "campaigns/$c.sqlite" ".backup '$tmp'"
    sqlite3 "$tmp" "PRAGMA journal_mode=DELETE;" >/dev/null
    mv -f "$tmp" "docs/results/$c.sqlite"
  done
  if compgen -G "campaigns/logs/*.log" >/dev/null; then
    for f in campaigns/logs/*.log; do
      cp "$f" "docs/results/logs/.$(basename "$f").tmp"
      mv -f "docs/results/logs/.$(basename "$f").tmp" "docs/results/logs/$(basename "$f")"
    done
  fi
  echo "$(date -u +%Y-%m-%dT%H:%M:%SZ) snapshot-results: ${names[*]}"
}

if ((every == 0)); then
  snapshot
  exit 0
fi
last=$SECONDS
while kill -0 "$pid" 2>/dev/null; do
  sleep 10
  if ((SECONDS - last >= every)); then
    snapshot
    last=$SECONDS
  fi
done
snapshot
