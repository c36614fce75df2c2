#!/usr/bin/env bash
# The main job on a bundled capture: install, build, then model the hex nut (and, once planning
# lands, plan and print its grasp).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/beamgrasp capture --sim --object hexnut --pose tilted --seed 7 --out out/demo-capture
