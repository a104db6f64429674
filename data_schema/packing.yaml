# A packing: particles in a periodic cell, with no contact history (gt-pack writes it).
schema: graintrace.packing
version: 1
extends: [graintrace.particles]
description: >
  The particle layout of particles.yaml plus /generation, which records how the packing was
  made: method "random" (gt-pack's random placement), "csv" or "lammps" (imported), and the
  solid fraction reached. Velocities and L are zero unless imported.
dimensions: {}
groups:
  /generation:
    attributes:
      method: {type: string}
      solid_fraction: {type: float64}
datasets: {}
