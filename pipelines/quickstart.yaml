# Quick start: 500 spheres of the paper's sizes, compacted to 100 kPa and compressed
# triaxially to 2 % axial strain, then every analysis. Minutes on 2 cores.
pipeline: quickstart
run_dir: runs/quickstart
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      count: 500
      solid_fraction: 0.4
      seed: 1
  compact:
    program: gt-compact
    inputs: [pack]
    outputs: [compacted.h5]
    params:
      target_pressure: 1.0e5
      friction: 0.6
  triax:
    program: gt-triax
    inputs: [compact]
    outputs: [triax.h5]
    params:
      final_strain: 0.02
      snapshot_strains: [0.0, 0.0001, 0.005, 0.01, 0.015]
  journal:
    program: gt-journal
    inputs: [triax]
    outputs: [journal.h5]
    params:
      strong_reference_strain: 0.005
  kinematics:
    program: gt-kinematics
    inputs: [triax]
    outputs: [kinematics.h5]
  graph:
    program: gt-graph
    inputs: [triax]
    outputs: [graph.h5]
    params:
      chi_strains: [0.0, 0.01]
      chain_reference_strain: 0.005
  report:
    program: gt-report
    inputs: [compact, triax, journal, kinematics, graph]
    outputs: [index.html]
  paraview:
    program: gt-xdmf
    inputs: [triax]
    outputs: [triax.xdmf]
