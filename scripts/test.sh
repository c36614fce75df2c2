#!/usr/bin/env bash
# Install, build, run the whole test suite (ctest), then the sanitizer subset (ASan + UBSan) and
# every fuzz target for BEAMGRASP_FUZZ_SECONDS each (default 15: about a minute in all).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)
bash scripts/sanitize.sh
bash scripts/fuzz.sh "${BEAMGRASP_FUZZ_SECONDS:-15}"
