#!/usr/bin/env bash
# Regenerates the bundled captures under datasets/ with the simulated rig (deterministic seeds).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BEAMGRASP:-./build/app/beamgrasp}
for object in hexnut bracket; do
  for pose in flat tilted; do
    "$bin" capture --sim --object "$object" --pose "$pose" --seed 1 --out "datasets/$object-$pose"
  done
done
du -sh datasets/*/
