# The paper's second assembly (Kuhn, contact transience): 6400 rigid clusters of seven
# overlapping spheres, "a larger central particle and six smaller satellite particles in an
# octahedral arrangement" (shape cluster7: Kuhn's DEMPLA members, central 0.8, satellites 0.6
# at 0.64, in units of the particle's nominal radius r; r follows the paper's size
# distribution, 0.075-0.28 mm, D50 0.165 mm, as for the spheres), compacted isotropically to
# 100 kPa, then compressed triaxially at constant p = 100 kPa to 46 % axial strain at inertial
# number 2.6e-4 (as the spheres; pipelines/paper-spheres.yaml says why), with the sphere
# study's law: jager (full Cattaneo-Mindlin history), mu 0.6, G 29 GPa, nu 0.15, Kuhn's
# damping. Contacts are between member spheres; the journal keeps
# them and their particle pairs ("neighbours", Table 2's two cluster columns).
#
# Void ratio: the paper's clusters are at e = 0.706. The friction search of gt-compact only
# makes a packing denser, and a 300-cluster scene at mu 0.6 settles at 0.693, already below
# the paper's (bench/results/2026-12-16-clusters.md): the compaction therefore runs at the law's
# friction with no target, and the report sets the void ratio it reaches beside the paper's.
# On the jammed paper states a cluster-step costs 2.4x a sphere-step on 2 threads (2.9x on
# one) and the step is 0.6x as long (its satellites are 0.6 r): measured on 2 cores, the
# compaction took 29 min and the loading runs at about 257 steps/s, some 7.8 h for its
# 7.2e6 steps (bench/results/2026-12-17-paper-clusters-partial.md); every long stage
# checkpoints, so run the same command again to resume.
pipeline: paper-clusters
run_dir: runs/paper-clusters
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      shape: cluster7
      count: 6400
      solid_fraction: 0.3
      diameter_min: 0.075e-3
      diameter_median: 0.165e-3
      diameter_max: 0.28e-3
      seed: 1
  compact:
    program: gt-compact
    inputs: [pack]
    outputs: [compacted.h5]
    params:
      # hertz_mindlin and no damping here, as for the spheres: the tangential history of the
      # compaction is discarded by the settle stage below.
      target_pressure: 1.0e5
      model: hertz_mindlin
      friction: 0.6
  settle:
    program: gt-compact
    inputs: [compact]
    outputs: [settled.h5]
    params:
      # Re-equilibrated at 100 kPa under the paper's law, as the sphere study (see
      # pipelines/paper-spheres.yaml for the damping's source); gt-triax inherits it.
      target_pressure: 1.0e5
      contact_override: true
      model: jager
      friction: 0.6
      normal_damping_ratio: 0.03
      tangential_damping_ratio: 0.03
      damping_only_sticking: true
      body_damping_ratio: 0.05
  triax:
    program: gt-triax
    inputs: [settle]
    outputs: [triax.h5]
    params:
      target_pressure: 1.0e5
      inertial_number: 2.6e-4
      final_strain: 0.46
      # Single-contact tracks (Figs. 5-6) follow sphere contacts, as the paper's do.
      track_count: 0
  journal:
    program: gt-journal
    inputs: [triax]
    outputs: [journal.h5]
    # Strong contacts of clusters are particle pairs by their total normal force (the paper's
    # rule): gt-triax journals them so for a cluster scene, and gt-journal reads them so.
  kinematics:
    program: gt-kinematics
    inputs: [triax]
    outputs: [kinematics.h5]
  graph:
    program: gt-graph
    inputs: [triax]
    outputs: [graph.h5]
  report:
    program: gt-report
    inputs: [settle, triax, journal, kinematics, graph]
    outputs: [index.html]
  paraview:
    program: gt-xdmf
    inputs: [triax]
    outputs: [triax.xdmf]
