# Quick start for the paper's second assembly: 300 octahedral 7-sphere clusters (Kuhn's
# members: central 0.8, six satellites 0.6 at 0.64, in units of the particle's nominal
# radius; sizes as the paper's, 0.075-0.28 mm), compacted to 100 kPa and compressed
# triaxially to 2 % axial strain, then every analysis. About 2 minutes on 2 cores (a cluster
# costs about 6 spheres per step, and its smaller members need a shorter step).
pipeline: quickstart-clusters
run_dir: runs/quickstart-clusters
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      shape: cluster7
      count: 300
      solid_fraction: 0.3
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
      # 0.005 % gives a small-strain pair (midpoint below 0.01 %, past the start-up transient).
      snapshot_strains: [0.0, 0.00005, 0.005, 0.01, 0.015]
      # Contact tracks (Figs. 5-6) follow sphere contacts only, as the paper's do.
      track_count: 0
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
