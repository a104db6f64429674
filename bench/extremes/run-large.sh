#!/usr/bin/env bash
# Large scenes (issue 11 §2): memory and time per step of gt-triax on N spheres, made by
# repeating a compacted state's cell (graintrace_tile_state), held in place for STEPS steps
# (mode: fixed) with every record on. Prints one Markdown row per scene: particles, peak
# resident memory (/usr/bin/time), the whole process's wall and CPU seconds (reading and
# writing included), the step time and rate from the stage's own timing line, and its split.
#
#   bench/extremes/run-large.sh STATE [COPIES...]    COPIES as NXxNYxNZ (default 2x2x4 = 16 copies)
#   BUILD=path (default build/release), STEPS (default 200), THREADS (default 1)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${BUILD:-$root/build/release}/bin
state=$1; shift
copies=("${@:-2x2x4}")
steps=${STEPS:-200}
threads=${THREADS:-1}
work=$(mktemp -d /tmp/gt-large.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "| copies | particles | peak RSS (MiB) | process wall / CPU s | s per step (stage timing) | particle-steps/s | split % (force / gather / integrate / neighbour / output) |"
echo "|---|---|---|---|---|---|---|"
for c in "${copies[@]}"; do
  IFS=x read -r nx ny nz <<< "$c"
  "$bin/graintrace_tile_state" -i "$state" -o "$work/tiled.h5" --set nx="$nx" --set ny="$ny" --set nz="$nz" --log-level warn
  /usr/bin/time -v "$bin/gt-triax" -i "$work/tiled.h5" -o "$work/held.h5" --threads "$threads" --set mode=fixed \
    --set steps="$steps" --set 'snapshot_strains=[0.0]' --set contact_override=true > "$work/log" 2>&1
  n=$(grep -m1 ' particles, D50' "$work/log" | sed -E 's/.*info: ([0-9]+) particles.*/\1/')
  rss=$(grep 'Maximum resident' "$work/log" | awk '{printf "%.0f", $NF / 1024}')
  wall=$(h5dump -a /provenance/run/wall_seconds "$work/held.h5" | grep '(0)' | sed 's/.*: //')
  cpu=$(h5dump -a /provenance/run/cpu_seconds "$work/held.h5" | grep '(0)' | sed 's/.*: //')
  rate=$(grep 'timing over' "$work/log" | sed -E 's/.*: ([0-9.e+]+) particle-steps.*/\1/')
  split=$(for k in force gather integrate neighbour output; do grep -m1 "info:   $k " "$work/log" | awk '{print $(NF-1)}'; done | paste -sd/ | sed 's|/| / |g')
  echo "| $c | $n | $rss | $(printf '%.1f / %.1f' "$wall" "$cpu") | $(awk -v n="$n" -v r="$rate" 'BEGIN{printf "%.4g", n / r}') | $rate | $split |"
done
