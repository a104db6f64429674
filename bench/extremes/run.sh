#!/usr/bin/env bash
# Numerical stability at the extremes (issue 11 §2): each case runs a small scene (150 spheres
# of the paper's sizes unless the case changes them) through gt-pack, gt-compact and, where the
# case is about loading, gt-triax, and records what happened: the exit code, the wall time, the
# stage's last line (its result, or its one-line refusal), and whether any NaN/Inf reached an
# output (gt-inspect over every file written). A case passes when it runs and writes finite
# outputs, or stops with exit 2 (input) / 3 (numerical) and one line naming the parameter;
# never a NaN in an output, never a hang (each stage runs under a timeout).
#
#   bench/extremes/run.sh [CASE...]     (default: every case; prints a Markdown table)
#   BUILD=path   graintrace build folder (default build/release)
#   TIMEOUT=s    per stage (default 900)
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${BUILD:-$root/build/release}/bin
limit=${TIMEOUT:-900}
work=$(mktemp -d /tmp/gt-extremes.XXXXXX)
trap 'rm -rf "$work"' EXIT

# name | pack settings | compact settings | triax settings ("-" : no loading stage)
cases=(
  "G 1 MPa|count=150|shear_modulus=1e6|-"
  "G 1 TPa|count=150|shear_modulus=1e12|final_strain=0.002"
  "nu -0.5|count=150|poisson_ratio=-0.5|final_strain=0.002"
  "nu 0.49|count=150|poisson_ratio=0.49|final_strain=0.002"
  "mu 0, undamped|count=150|friction=0|-"
  "mu 0, damped|count=150|friction=0 normal_damping_ratio=0.03|final_strain=0.002"
  "mu 0, damped always|count=150|friction=0 normal_damping_ratio=0.03 damping_only_sticking=false|final_strain=0.002"
  "mu 10|count=150|friction=10|final_strain=0.002"
  "size ratio 1:10|count=150 diameter_min=0.03e-3 diameter_median=0.165e-3 diameter_max=0.3e-3|-|final_strain=0.002"
  "size ratio 1:20|count=150 diameter_min=0.015e-3 diameter_median=0.165e-3 diameter_max=0.3e-3|-|final_strain=0.002"
  "dt 0.9 critical|count=150|safety_factor=0.9|final_strain=0.002 safety_factor=0.9"
  "dt 1.1 critical|count=150|time_step=@1.1 force_time_step=true|-"
  "dt 2 critical|count=150|time_step=@2 force_time_step=true|-"
  "dt 4 critical|count=150|time_step=@4 force_time_step=true|-"
  "p 1 kPa|count=150|target_pressure=1e3|final_strain=0.002 target_pressure=1e3"
  "p 10 MPa|count=150|target_pressure=1e7|final_strain=0.002 target_pressure=1e7"
  "I 0.1|count=150|-|final_strain=0.05 inertial_number=0.1"
  "strain 60 %|count=150|-|final_strain=0.6 inertial_number=1e-2 snapshot_strains=[0.0,0.3]"
)

# --set arguments; time_step=@F becomes F x the scene's critical step (as gt-compact reports it).
sets() {
  [[ $1 == - ]] && return
  local kv
  for kv in $1; do
    if [[ $kv == time_step=@* ]]; then
      local factor=${kv#time_step=@}
      local line; line=$("$bin/gt-compact" -i "$d/p.h5" -o "$d/probe.h5" --threads 1 --set mode=fixed --set steps=1 2>&1 | grep -m1 'of the critical step')
      kv="time_step=$(echo "$line" | sed -E 's/.*dt ([0-9.e+-]+) s \(([0-9.e+-]+) of the critical.*/\1 \2/' | awk -v f="$factor" '{printf "%.6g", f * $1 / $2}')"
    fi
    printf -- "--set %s " "$kv"
  done
}

# Runs one stage; prints "code|seconds|last line".
stage() {
  local log=$1; shift
  local t0=$SECONDS
  timeout "$limit" "$@" > "$log" 2>&1
  local code=$?
  local last
  last=$(grep -v 'info:   ' "$log" | grep -v 'timing over' | tail -1 | sed 's/^[0-9T:.-]* //; s/|/\//g' | cut -c1-220)
  echo "$code|$((SECONDS - t0))|$last"
}

# "yes" when the state an output carries (particles, contacts, cell, and a triax file's series)
# holds no NaN/Inf, else the first dataset that does. (Not the whole file: a journal marks
# "not yet known" with NaN by design, data_schema/triax.yaml.)
finite() {
  local f g bad=""
  for f in "$@"; do
    [[ -f $f ]] || continue
    for g in /particles /contacts /cell /series; do
      h5dump -g "$g" "$f" > "$work/dump.txt" 2>/dev/null || continue
      if grep -qiE '(^|[ ,(:])-?(nan|inf)([ ,)]|$)' "$work/dump.txt"; then bad="$(basename "$f") $g"; break 2; fi
    done
  done
  [[ -z $bad ]] && echo yes || echo "NO ($bad)"
}

echo "| case | stage | exit | wall s | last line | outputs finite |"
echo "|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  IFS='|' read -r name pack compact triax <<< "$c"
  if [[ $# -gt 0 ]]; then want=0; for w in "$@"; do [[ $name == "$w" ]] && want=1; done; [[ $want == 1 ]] || continue; fi
  d="$work/${name// /_}"; mkdir -p "$d"
  r=$(stage "$d/pack.log" "$bin/gt-pack" $(sets "$pack") --set solid_fraction=0.35 -o "$d/p.h5")
  if [[ ${r%%|*} != 0 ]]; then echo "| $name | gt-pack | ${r//|/ | } | $(finite "$d/p.h5") |"; continue; fi
  r=$(stage "$d/compact.log" "$bin/gt-compact" -i "$d/p.h5" -o "$d/c.h5" --threads 1 $(sets "$compact"))
  echo "| $name | gt-compact | ${r//|/ | } | $(finite "$d/c.h5") |"
  [[ ${r%%|*} != 0 || $triax == - ]] && continue
  r=$(stage "$d/triax.log" "$bin/gt-triax" -i "$d/c.h5" -o "$d/t.h5" --threads 1 --set contact_override=true $(sets "$triax"))
  echo "| $name | gt-triax | ${r//|/ | } | $(finite "$d/t.h5") |"
done
