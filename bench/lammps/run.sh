#!/usr/bin/env bash
# Side-by-side benchmark: the same jammed 6400-sphere packing (~100 kPa), the same Hertz-Mindlin
# model (E = 2G(1+nu), G = 29 GPa, nu = 0.15, mu = 0.6, no damping), time step, skin and static
# periodic box, stepped by LAMMPS (pair_style granular, fix nve/sphere) and by graintrace (1 and
# 2 threads). Prints each rate in particle-steps/s and the graintrace / LAMMPS ratio.
#
#   bench/lammps/run.sh [STEPS]          (default 2000)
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
"$side" export "$work/jammed.data" "$work/params.in"

# (c) LAMMPS: loop time over STEPS (its setup, the first neighbour build, is outside the loop).
lammps_rate() {  # log file -> particle-steps/s
  awk '/^Loop time of/ {loop = $4; steps = $9; atoms = $12} END {printf "%.6g", steps * atoms / loop}' "$1"
}
run_lammps() {  # ranks log
  local launcher=()
  if [[ $1 -gt 1 ]]; then
    launcher=(mpirun -np "$1")
    [[ $(id -u) -eq 0 ]] && launcher+=(--allow-run-as-root)
  fi
  (cd "$work" && "${launcher[@]}" "$lmp" -in "$root/bench/lammps/in.granular" -var data jammed.data \
      -var params params.in -var steps "$steps" -var tangential "$tangential" -log "$2" -echo none -screen none)
  echo "LAMMPS ($lmp, $1 rank(s), tangential $tangential): $(grep '^Loop time' "$2")"
  awk '/^Step/ {getline a; getline b; print "LAMMPS thermo (step ke press):", b}' "$2"
  grep -E '^(Pair|Neigh|Comm|Modify|Other) ' "$2" | sed 's/^/LAMMPS split: /'
}
# (d) graintrace on 1 and 2 threads, same packing and steps. The three runs alternate REPEAT
# times and each keeps its best rate: other jobs on a shared machine only ever slow a run down.
max() { awk -v a="$1" -v b="$2" 'BEGIN {print (b > a ? b : a)}'; }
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
