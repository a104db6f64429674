#!/usr/bin/env bash
# Quick start: set up, build, and run pipelines/quickstart.yaml end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/release/bin/gt-run pipelines/quickstart.yaml "$@"
echo "quickstart: outputs are in $(pwd)/runs/quickstart (inspect one with build/release/bin/gt-inspect FILE)"
