# The speed-accuracy trade (issue 11, docs/tradeoff.md): what each setting a user chooses costs
# in time and moves in the results, one setting at a time about the paper's (the params below,
# as in pipelines/paper-spheres.yaml), against the finest setting of each axis, with the
# scatter of three seeds as the noise floor.
#
# Scene: 1600 spheres of the paper's grading (a quarter of the paper's 6400: the cell is 1.6x
# smaller in each direction, still 25 diameters of D50 wide), compacted to the paper's void
# ratio 0.576 by the same friction search, settled under jager with Kuhn's damping, loaded at
# constant p = 100 kPa to -eps11 = 5 %, which keeps a branch at the paper's I near 6 CPU
# minutes. The 6400-sphere paper scene peaks late (11-15 %, bench/results/2026-12-16-paper-
# spheres-46pct.md); this 1600-sphere one peaked within 5 % (3.4 %, bench/results/2026-12-16-
# tradeoff.md), and where a branch does not, "peak phi" is the largest phi up to 5 %.
# Snapshots, chi and the chain reference are placed inside 5 % (0.03 stands for the paper's 6 %).
#
# Cost: every branch records its CPU and wall seconds (cost.* in measures.yaml); the whole
# study is about 4 CPU hours (the 6400-sphere branch and safety_factor 0.05 are half of it).
# Resume by running the same command again; -j 2 runs two branches at once.
pipeline: tradeoff
run_dir: runs/tradeoff
stages:
  pack:
    program: gt-pack
    outputs: [packing.h5]
    params:
      count: 1600
      seed: 1
      solid_fraction: 0.4
      diameter_min: 0.075e-3
      diameter_median: 0.165e-3
      diameter_max: 0.28e-3
  compact:
    program: gt-compact
    inputs: [pack]
    outputs: [compacted.h5]
    params:
      target_pressure: 1.0e5
      model: hertz_mindlin
      friction: 0.6
      target_void_ratio: 0.576
  settle:
    program: gt-compact
    inputs: [compact]
    outputs: [settled.h5]
    params:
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
      # The law is the settled state's (jager, Kuhn's damping) unless a variant overrides it,
      # which contact_override allows; the reference keeps it unchanged.
      contact_override: true
      model: jager
      friction: 0.6
      normal_damping_ratio: 0.03
      tangential_damping_ratio: 0.03
      damping_only_sticking: true
      body_damping_ratio: 0.05
      target_pressure: 1.0e5
      inertial_number: 2.6e-4
      final_strain: 0.05
      snapshot_strains: [0.0, 2.5e-5, 5.0e-5, 7.5e-5, 0.01, 0.02, 0.03, 0.031, 0.04]
  journal:
    program: gt-journal
    inputs: [triax]
    outputs: [journal.h5]
  kinematics:
    program: gt-kinematics
    inputs: [triax]
    outputs: [kinematics.h5]
  graph:
    program: gt-graph
    inputs: [triax]
    outputs: [graph.h5]
    params:
      chi_strains: [2.5e-5, 0.03]
      chain_reference_strain: 0.03
  report:
    program: gt-report
    inputs: [settle, triax, journal, kinematics, graph]
    outputs: [index.html]
  tradeoff:
    program: gt-tradeoff
    inputs: ['report[*]']
    outputs: [index.html]
    params:
      # Damping has no "finer" end: it is measured against the paper's setting. The recording
      # axes against their most detailed setting (a strong/weak check every step, a series row
      # every 100 steps, every snapshot: the reference), named here because their costs differ
      # by less than a shared machine's noise. Every other axis against its most expensive
      # setting (I 1e-4, safety factor 0.05, jager, 6400 spheres).
      finest: [body_damping_ratio=reference, strong_check_interval=1, series_interval=100, snapshot_strains=reference]
# One setting at a time; the reference is the params above. A group of keys is one setting
# (damping off, and strong: all three ratios together). strong_check_interval, series_interval
# and snapshot_strains change what is recorded, not the motion: their cost and their effect
# on the journal and the tables.
variants:
  - {pack.seed: [2, 3]}
  - {triax.inertial_number: [1.0e-2, 3.0e-3, 1.0e-3, 1.0e-4]}
  - {triax.safety_factor: [0.05, 0.1, 0.6, 0.9]}
  - {triax.model: [linear, hertz_mindlin]}
  - {triax.normal_damping_ratio: [0.0], triax.tangential_damping_ratio: [0.0], triax.body_damping_ratio: [0.0]}
  - {triax.normal_damping_ratio: [0.1], triax.tangential_damping_ratio: [0.1], triax.body_damping_ratio: [0.1]}
  - {pack.count: [500, 6400]}
  - {triax.strong_check_interval: [1, 1000]}
  - {triax.series_interval: [100, 10000]}
  - {triax.snapshot_strains: [[0.0, 2.5e-5, 0.01, 0.03, 0.031, 0.04]]}
