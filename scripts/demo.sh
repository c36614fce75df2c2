#!/usr/bin/env bash
# The main job on a bundled capture: install, build, then model the tilted hex nut and print the
# model's summary and its accuracy against the capture's truth. (Planning lands with issue 4.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/beamgrasp model datasets/hexnut-tilted --out out/hexnut-tilted --eval
