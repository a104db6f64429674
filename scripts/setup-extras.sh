#!/usr/bin/env bash
# Optional extras for the tests that need outside programs: headless Chromium (the report is
# checked in a real browser), and SLURM with munge (the slurm executor's tests start a
# single-node cluster of their own, tests/pipeline/slurm/start-slurm.sh). Tests skip with a
# message where they are absent; CI installs them (.ci/run). Safe to run again: installs only
# what is missing. ParaView (`paraview`, `python3-paraview`) drives
# GtXdmf.PvpythonOpensTheNamedBlocksAndRunsTheShippedScript, which still fails against
# ParaView 5.11 (block names read back as None; the offscreen screenshot crashes), so it is
# not installed here until that test passes (issue 14).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-packages.sh setup-extras chromium slurm-wlm munge
