# The paper's sphere assembly: 6400 spheres, 0.075-0.28 mm, D50 0.165 mm (Kuhn, contact transience).
pipeline: paper-spheres
run_dir: runs/paper-spheres
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      count: 6400
      solid_fraction: 0.3
      diameter_min: 0.075e-3
      diameter_median: 0.165e-3
      diameter_max: 0.28e-3
      seed: 1
