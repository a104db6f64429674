#!/usr/bin/env bash
# Two side-by-side benchmarks against LAMMPS, static (the force kernel) and triaxial (the whole
# loading stage).
#
# Static: the same jammed 6400-sphere packing (~100 kPa), the same Hertz-Mindlin
# model (E = 2G(1+nu), G = 29 GPa, nu = 0.15, mu = 0.6, no damping), time step, skin and static
# periodic box, stepped by LAMMPS (pair_style granular, fix nve/sphere) and by graintrace (1 and
# 2 threads). Prints each rate in particle-steps/s and the graintrace / LAMMPS ratio.
#
#   bench/lammps/run.sh [STEPS]          (default 2000)
#
# Triaxial (issue 9's comparison): the same compacted state (STATE, default the paper's 6400-sphere
# scene made once by bench/common/paper_state.sh), the same Hertz-Mindlin model, time step and
# axial strain rate, STEPS steps, each run a whole process timed from start to exit (reading,
# setup, output included): LAMMPS with fix deform x (erate, remap v) and press/berendsen on y and z
# (in.triax, no dumps), against gt-triax with its journal, series, snapshots and lateral servo
# (constant mean stress). Both start the contacts with no tangential history. 1 and 2
# threads / MPI ranks, alternating REPEAT times, the load average printed before every run.
#
#   bench/lammps/run.sh triax [STEPS]    (default 20000)
#   STATE=file.h5     the graintrace.state to load (default: the paper scene, cached)
#   RATE=15.4         axial strain rate, s-1
#   DAMPING=on        gt-triax with the paper scene's damping (viscous 0.03 of critical at the
#                     contacts while sticking, body damping 0.05) and LAMMPS with tsuji damping of
#                     the same restitution (0.91 for 0.03 of critical) on normal and tangential
#                     springs; DAMPING=off runs both undamped
#   BUILD=path        graintrace build folder (default build/release; configured here if missing)
#   TANGENTIAL=name   LAMMPS tangential model (default mindlin_rescale/force: force history,
#                     rescaled by a_new/a_old on unloading, as graintrace's hertz_mindlin)
#   LAMMPS_RANKS=2    also run LAMMPS on 2 MPI ranks (the Debian build has no OpenMP styles)
#   REPEAT=n          alternate the runs n times and keep each one's best rate (default 3)
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build/release}
steps=${1:-2000}
tangential=${TANGENTIAL:-mindlin_rescale/force}

# (a) LAMMPS from the Debian package when no binary is on the PATH.
lmp=""
for candidate in lmp lmp_serial lmp_stable; do
  if command -v "$candidate" > /dev/null 2>&1; then lmp=$candidate; break; fi
done
if [[ -z $lmp ]]; then
  echo "LAMMPS not found: installing the Debian package lammps" >&2
  sudo_cmd=""
  [[ $(id -u) -ne 0 ]] && sudo_cmd=sudo
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq lammps
  lmp=lmp
fi

# (b) The graintrace half (bench/lammps/lammps_side.cpp); it makes and caches the packing.
side=$build/bin/graintrace_lammps_side
if [[ ! -x $side ]]; then
  [[ -f $build/CMakeCache.txt ]] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" -j"${JOBS:-1}" --target graintrace_lammps_side > /dev/null
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "load before: $(uptime)"
max() { awk -v a="$1" -v b="$2" 'BEGIN {print (b > a ? b : a)}'; }
mpi_launcher() {  # ranks -> the mpirun words for that many ranks (none for 1)
  if [[ $1 -gt 1 ]]; then
    printf '%s\n' mpirun -np "$1" --oversubscribe --bind-to none
    [[ $(id -u) -eq 0 ]] && printf '%s\n' --allow-run-as-root
  fi
  return 0
}

if [[ ${1:-} == triax ]]; then
  steps=${2:-20000}
  rate=${RATE:-15.4}
  state=${STATE:-}
  if [[ -z $state ]]; then
    source "$root/bench/common/paper_state.sh"
    state=$(paper_state "$build/bin" "${GT_BENCH_DIR:-$root/build/bench-contact-models}" 2)
  fi
  "$side" export-state "$state" "$work/state.data" "$work/params.in"
  dt=$(awk '$2 == "dt" {print $4}' "$work/params.in")
  gt_damping=()
  lammps_damping=(-var damping viscoelastic -var ncoeff 0 -var tcoeff 0)
  if [[ ${DAMPING:-on} == on ]]; then
    gt_damping=(--set normal_damping_ratio=0.03 --set tangential_damping_ratio=0.03 --set damping_only_sticking=true
                --set body_damping_ratio=0.05)
    # Restitution of a linear spring-dashpot at 0.03 of critical: exp(-pi z / sqrt(1 - z^2)).
    lammps_damping=(-var damping tsuji -var ncoeff "$(awk 'BEGIN {z = 0.03; printf "%.6f", exp(-3.141592653589793 * z / sqrt(1 - z * z))}')" -var tcoeff 1)
  fi
  strain=$(awk -v n="$steps" -v dt="$dt" -v r="$rate" 'BEGIN {printf "%.10g", n * dt * r}')
  echo "triaxial: $state, dt $dt s, axial rate $rate s-1, $steps steps (-eps11 $strain), damping ${DAMPING:-on}"
  whole() {  # command... -> wall seconds of the whole process
    local t0 t1
    t0=$(date +%s.%N)
    "$@"
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}'
  }
  declare -A best=([g1]=0 [g2]=0 [l1]=0 [l2]=0)
  for ((r = 1; r <= ${REPEAT:-3}; ++r)); do
    for ranks in 1 2; do
      mapfile -t launcher < <(mpi_launcher "$ranks")
      load=$(cut -d' ' -f1-3 /proc/loadavg)
      wall=$(cd "$work" && whole "${launcher[@]}" "$lmp" -in "$root/bench/lammps/in.triax" -var data state.data \
               -var params params.in -var steps "$steps" -var erate "-$rate" "${lammps_damping[@]}" \
               -log lammps.log -echo none -screen none)
      this=$(awk -v n="$steps" -v w="$wall" '/^Loop time of/ {atoms = $12} END {printf "%.6g", n * atoms / w}' "$work/lammps.log")
      echo "rep $r, load $load: LAMMPS $ranks rank(s) whole process $wall s, $this particle-steps/s ($(grep '^Loop time' "$work/lammps.log"))"
      awk '/^ *Step/ {getline; getline; print "  LAMMPS end (step ke press pxx pyy pzz):", $0}' "$work/lammps.log"
      best[l$ranks]=$(max "${best[l$ranks]}" "$this")
      load=$(cut -d' ' -f1-3 /proc/loadavg)
      rm -f "$work/triax.h5"
      # --fixed-threads: every step on the threads asked for (the thread governor would put some
      # steps on one, which is not the scaling this measures).
      wall=$(whole "$build/bin/gt-triax" --threads "$ranks" --fixed-threads -i "$state" -o "$work/triax.h5" --set contact_override=true \
               --set axial_strain_rate="$rate" --set final_strain="$strain" "${gt_damping[@]}" 2> "$work/gt.log")
      # "timing over N steps of C particles on T thread(s): ..."
      n=$(awk '/timing over/ {for (i = 1; i <= NF; ++i) if ($(i) == "over") print $(i + 1)}' "$work/gt.log")
      count=$(awk '/timing over/ {for (i = 1; i <= NF; ++i) if ($(i) == "of") print $(i + 1)}' "$work/gt.log")
      this=$(awk -v n="$n" -v c="$count" -v w="$wall" 'BEGIN {printf "%.6g", n * c / w}')
      echo "rep $r, load $load: gt-triax $ranks thread(s) whole process $wall s, $this particle-steps/s ($n steps)"
      grep -E ' (force|gather|integrate|neighbour|output|journal|other) +[0-9.]+ s' "$work/gt.log" | sed 's/^gt-triax info: */  gt-triax split: /'
      best[g$ranks]=$(max "${best[g$ranks]}" "$this")
    done
  done
  echo "--- best of ${REPEAT:-3} (whole process)"
  awk -v g1="${best[g1]}" -v g2="${best[g2]}" -v l1="${best[l1]}" -v l2="${best[l2]}" 'BEGIN {
    printf "gt-triax 1 thread %.4g, 2 threads %.4g; LAMMPS 1 rank %.4g, 2 ranks %.4g particle-steps/s\n", g1, g2, l1, l2
    printf "ratio gt-triax/LAMMPS whole stage: 1 thread %.3f, 2 threads/ranks %.3f; gt-triax 2/1 threads %.3f\n", g1 / l1, g2 / l2, g2 / g1
  }'
  echo "load after: $(uptime)"
  exit 0
fi

"$side" export "$work/jammed.data" "$work/params.in"

# (c) LAMMPS: loop time over STEPS (its setup, the first neighbour build, is outside the loop).
lammps_rate() {  # log file -> particle-steps/s
  awk '/^Loop time of/ {loop = $4; steps = $9; atoms = $12} END {printf "%.6g", steps * atoms / loop}' "$1"
}
run_lammps() {  # ranks log
  local launcher
  mapfile -t launcher < <(mpi_launcher "$1")
  (cd "$work" && "${launcher[@]}" "$lmp" -in "$root/bench/lammps/in.granular" -var data jammed.data \
      -var params params.in -var steps "$steps" -var tangential "$tangential" -log "$2" -echo none -screen none)
  echo "LAMMPS ($lmp, $1 rank(s), tangential $tangential): $(grep '^Loop time' "$2")"
  awk '/^Step/ {getline a; getline b; print "LAMMPS thermo (step ke press):", b}' "$2"
  grep -E '^(Pair|Neigh|Comm|Modify|Other) ' "$2" | sed 's/^/LAMMPS split: /'
}
# (d) graintrace on 1 and 2 threads, same packing and steps. The three runs alternate REPEAT
# times and each keeps its best rate: other jobs on a shared machine only ever slow a run down.
lammps1=0
declare -A rate=([1]=0 [2]=0)
for ((r = 1; r <= ${REPEAT:-3}; ++r)); do
  echo "--- repetition $r (load $(cut -d' ' -f1-3 /proc/loadavg))"
  run_lammps 1 "$work/lammps1.log"
  this=$(lammps_rate "$work/lammps1.log")
  echo "LAMMPS 1 rank: $this particle-steps/s"
  lammps1=$(max "$lammps1" "$this")
  for threads in 1 2; do
    out=$("$side" run "$steps" "$threads")
    echo "$out"
    this=$(echo "$out" | awk '/particle-steps/ {for (i = 2; i <= NF; ++i) if ($(i) == "particle-steps/s,") print $(i - 1)}')
    rate[$threads]=$(max "${rate[$threads]}" "$this")
  done
done
if [[ ${LAMMPS_RANKS:-1} -gt 1 ]]; then
  run_lammps "$LAMMPS_RANKS" "$work/lammps${LAMMPS_RANKS}.log"
  echo "LAMMPS $LAMMPS_RANKS ranks: $(lammps_rate "$work/lammps${LAMMPS_RANKS}.log") particle-steps/s"
fi
echo "--- best of ${REPEAT:-3}"
awk -v g1="${rate[1]}" -v g2="${rate[2]}" -v l="$lammps1" 'BEGIN {
  printf "graintrace 1 thread %.4g, 2 threads %.4g, LAMMPS 1 rank %.4g particle-steps/s\n", g1, g2, l
  printf "ratio graintrace/LAMMPS: 1 thread %.3f, 2 threads %.3f; graintrace 2/1 threads %.3f\n", g1 / l, g2 / l, g2 / g1
}'
echo "load after: $(uptime)"
