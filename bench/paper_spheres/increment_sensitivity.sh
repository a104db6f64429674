#!/bin/bash
# Does Table 1 depend on the strain increment of a snapshot pair? (issue 8.) The paper's
# motions are rates (L dt, Eqs. 9-10), ours differences over pairs 1e-5 apart. From SETTLED,
# gt-triax with the paper-spheres loading PARAMS runs to 1.02 % with snapshots at 5e-5 and
# 1 % and at increments of ~5e-7, 1e-6, 1e-5 (and 1e-4 at 1 %) after them; the pairs are
# re-formed from those snapshots (h5copy) and gt-kinematics prints each pair's std xi1.
# usage: bench/paper_spheres/increment_sensitivity.sh BIN_DIR SETTLED PARAMS WORK_DIR
set -euo pipefail
bin=$1; settled=$2; params=$3; work=$4
mkdir -p "$work"
"$bin/gt-triax" -i "$settled" -o "$work/triax.h5" --params "$params" --set final_strain=0.0102 \
  --set "snapshot_strains=[5.0e-5, 5.05e-5, 5.1e-5, 6.0e-5, 0.01, 0.0100005, 0.010001, 0.01001, 0.0101]" \
  --set snapshot_increment=1.0e-7 --set "records=[snapshots]" --set track_count=0 --set checkpoint_minutes=0 \
  2> "$work/triax.log"
cp "$work/triax.h5" "$work/pairs.h5"
# key, first snapshot, second snapshot (snapshot k b lies one step after k a)
for spec in "20 0a 1a" "21 0a 2a" "22 0a 3a" "23 4a 4b" "24 4a 5a" "25 4a 6a" "26 4a 7a" "27 4a 8a"; do
  set -- $spec
  h5copy -i "$work/triax.h5" -o "$work/pairs.h5" -s "/snapshots/$2" -d "/snapshots/${1}a"
  h5copy -i "$work/triax.h5" -o "$work/pairs.h5" -s "/snapshots/$3" -d "/snapshots/${1}b"
done
"$bin/gt-kinematics" -i "$work/pairs.h5" -o "$work/kinematics.h5" --set "pairs=[20, 21, 22, 23, 24, 25, 26, 27]" \
  --set transient_strain=0.0 2> "$work/kinematics.log"
dump() { h5dump -y -w 0 -m %.6g -d "$1" "$work/kinematics.h5" | awk '/DATA \{/{f=1;next} /^ *\}/{if(f) exit} f' | tr ',' '\n' | tr -d ' "' | grep -v '^$'; }
paste -d' ' <(dump /pairs/key) <(dump /pairs/strain | paste -d' ' - -) <(dump /pairs/standard_deviation | paste -d' ' - - - - - - - - - -) |
  awk 'BEGIN {print "pair  -eps11 from   increment   std xi1: centers_t  rigid_t  roll  migration_p"}
       {printf "%4s  %.6g  %.3g  %8.3f %8.3f %8.3f %8.3f\n", $1, -$2, $2 - $3, $4, $6, $8, $10}'
