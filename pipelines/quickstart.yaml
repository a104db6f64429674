# Quick start: a small scene that runs end to end in minutes on 2 cores.
pipeline: quickstart
run_dir: runs/quickstart
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      count: 500
      solid_fraction: 0.3
      seed: 1
