#!/usr/bin/env bash
# Cost of the contact models on the paper's 6400-sphere scene: one compacted state (hertz_mindlin,
# 100 kPa), then the same triaxial loading (inertial number 3e-4, constant p) under
# hertz_mindlin and under jager (contact_override: the jager run starts its contacts with no
# tangential history), whole-process wall time and the stage's own particle-steps/s, and the
# jager legs per touching contact at the end (mean, max). Run on an otherwise idle machine.
# Usage: bench/contact_models/run.sh [final_strain (default 0.005)] [threads (default 1)]
set -euo pipefail
cd "$(dirname "$0")/../.."
strain=${1:-0.005}
threads=${2:-1}
bin=build/release/bin
work=${GT_BENCH_DIR:-build/bench-contact-models}
source bench/common/paper_state.sh
state=$(paper_state "$bin" "$work" "$threads")
for model in hertz_mindlin jager; do
  start=$(date +%s.%N)
  "$bin/gt-triax" --threads "$threads" -i "$state" -o "$work/triax-$model.h5" \
    --set model=$model --set contact_override=true --set inertial_number=3e-4 --set final_strain="$strain" \
    --set 'snapshot_strains=[0.0]' --set checkpoint_minutes=0 2> "$work/triax-$model.log"
  end=$(date +%s.%N)
  rate=$(grep -o '[0-9.e+]* particle-steps/s' "$work/triax-$model.log" | tail -1)
  echo "$model: wall $(echo "$end - $start" | bc) s, $rate (threads $threads, -eps11 to $strain)"
done
# Legs per touching jager contact at the end: field `legs`, column 9 of the 83-double record.
file="$work/triax-jager.h5"
contacts=$(h5ls "$file/contacts/history" | grep -o '{[0-9]*' | tr -d '{')
h5dump -d /contacts/history -s "0,9" -c "$contacts,1" -y "$file" | sed -n '/DATA {/,/}/p' | grep -v 'DATA\|}' |
  tr ',' '\n' | awk -v budget=12 'NF {legs = $1 + 0; sum += legs; if (legs > max) max = legs; full += (legs == budget); n++}
    END {printf "jager legs per touching contact: mean %.2f, max %d, at the budget %.1f %% of %d contacts\n",
         sum / n, max, 100 * full / n, n}'
