# Sourced by the benchmarks that run whole stages on the paper's sphere scene. Defines
# paper_state BIN WORK THREADS: prints the path of a compacted 6400-sphere state (the paper's
# size distribution, seed 1, hertz_mindlin, 100 kPa, no damping), made once in WORK with
# gt-pack and gt-compact (a few minutes) and reused after that.
paper_state() {
  local bin=$1 work=$2 threads=$3
  mkdir -p "$work"
  if [ ! -f "$work/compacted.h5" ]; then
    "$bin/gt-pack" --log-level warn --set count=6400 --set solid_fraction=0.4 --set diameter_min=0.075e-3 \
      --set diameter_median=0.165e-3 --set diameter_max=0.28e-3 --set seed=1 -o "$work/packing.h5" >&2
    "$bin/gt-compact" --log-level warn --threads "$threads" -i "$work/packing.h5" -o "$work/compacted.h5" >&2
  fi
  echo "$work/compacted.h5"
}
