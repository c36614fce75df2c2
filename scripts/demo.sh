#!/usr/bin/env bash
# The main job on a bundled capture: install, build, then model the tilted hex nut, plan a grasp,
# and print it (with its check against the capture's truth). The grasp is out/hexnut-tilted/grasp.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/beamgrasp plan datasets/hexnut-tilted --out out/hexnut-tilted --eval --render
