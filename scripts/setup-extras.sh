#!/usr/bin/env bash
# Optional extras for the tests that need outside programs; they skip with a message where
# these are absent, and CI installs them (.ci/run). Safe to run again: installs only what is
# missing.
# - chromium: the report checked in a real browser (GtReport.HeadlessChromium...).
# - paraview, python3-paraview (pvpython), xvfb, xauth: the XDMF opened in ParaView 5.11 and
#   the shipped script's screenshot (GtXdmfParaView.*). Debian's ParaView renders through X
#   only (no EGL or OSMesa build), so without a display the tests run pvpython under Xvfb.
#   On top of the rest, about 260 packages and 250 MB to download (1.4 GB installed).
# - slurm-wlm, munge: the slurm executor's tests start a single-node cluster of their own
#   (tests/pipeline/slurm/start-slurm.sh).
# - lammps, openmpi-bin: gt-lammps runs the loading as `mpirun -np N lmp` (Debian's LAMMPS
#   29 Sep 2021 with the GRANULAR package; its tests compare it with gt-triax: GtLammps / Lammps.*).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-packages.sh setup-extras chromium paraview python3-paraview xvfb xauth slurm-wlm munge lammps openmpi-bin
