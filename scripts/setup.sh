#!/usr/bin/env bash
# Installs what graintrace needs from Debian 12 packages (only what is missing, saying what),
# then configures and builds the release preset. Safe to run again: it does only what is left.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libyaml-cpp-dev libspdlog-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev libssl-dev gnuplot-nox
)
scripts/install-packages.sh setup "${packages[@]}"

preset=${GRAINTRACE_PRESET:-release}
jobs=$(nproc)
echo "setup: configuring and building preset '$preset' with $jobs jobs"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
echo "setup: programs are in build/$preset/bin"
