# The quick start with its loading stage sent to LAMMPS over MPI (gt-lammps, docs/lammps.md):
# the same 500 spheres, compacted by gt-compact, compressed triaxially to 2 % axial strain by
# `mpirun -np 2 lmp`, then every analysis on the LAMMPS-made triax.h5. Needs the Debian
# packages lammps and openmpi-bin (scripts/setup-extras.sh).
pipeline: quickstart-lammps
run_dir: runs/quickstart-lammps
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
    program: gt-lammps
    inputs: [compact]
    outputs: [triax.h5]
    params:
      ranks: 2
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
