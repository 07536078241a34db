#!/usr/bin/env bash
# The main job: set up, build, and make the simulated Go1 trot 1 m forward and stand (configs/walk.yaml).
# Writes runs/walk/{config.yaml,log.csv,summary.json}. Extra args go to `wbmppi run`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/wbmppi run configs/walk.yaml --out runs/walk "$@"
