#!/bin/bash
# Cost of a step on a jammed state (issue 10): gt-triax from STATE for STEPS steps (track_count 0,
# axial rate 15.4 /s, no checkpoints) on THREADS threads; prints the wall time and the stage's own
# timing line. DT is the state's time step (gt-triax logs it), used to turn STEPS into a strain.
# usage: bench/clusters/jammed_cost.sh BIN_DIR STATE DT THREADS STEPS
set -euo pipefail
bin=$1; state=$2; dt=$3; threads=$4; steps=$5
strain=$(awk -v n="$steps" -v dt="$dt" 'BEGIN{printf "%.10g", n*dt*15.4}')
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
t0=$(date +%s.%N)
"$bin/gt-triax" --threads "$threads" -i "$state" -o "$work/out.h5" --set axial_strain_rate=15.4 \
  --set final_strain="$strain" --set checkpoint_minutes=0 --set track_count=0 2> "$work/log"
t1=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v s="$state" -v t="$threads" \
  '/timing over/{sub(/^.*timing over /,""); tm=$0} END{printf "%s T=%s wall %.2f s | %s\n", s, t, b-a, tm}' "$work/log"
