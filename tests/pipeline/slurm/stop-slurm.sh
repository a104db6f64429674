#!/usr/bin/env bash
# Stops the test cluster start-slurm.sh started in DIR: slurmd, slurmctld, then munged, each
# by the pid in its pid file (never by name), waiting up to 10 s for each to exit.
# Usage: stop-slurm.sh DIR. Leaves DIR (logs included) for the caller to remove.
set -uo pipefail
dir=${1:?usage: stop-slurm.sh DIR}
stop() {
  local file=$1 pid
  [ -s "$file" ] || return 0
  pid=$(cat "$file")
  [[ $pid =~ ^[0-9]+$ ]] || return 0
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null
}
stop "$dir/slurmd.pid"
stop "$dir/slurmctld.pid"
stop "$dir/munge/munged.pid"
exit 0
