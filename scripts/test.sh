#!/usr/bin/env bash
# Install, build, run the whole test suite (ctest), then the sanitizer subset (ASan + UBSan),
# every fuzz target for BEAMGRASP_FUZZ_SECONDS each (default 15: about a minute in all), and the
# soak: the fuzz corpora (seeds and what the fuzzers grew) replayed through the CLI under 1 GiB of
# address space and 10 s an input, every exit status documented (scripts/soak_replay.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)
bash scripts/sanitize.sh
bash scripts/fuzz.sh "${BEAMGRASP_FUZZ_SECONDS:-15}"
python3 scripts/soak_replay.py build/app/beamgrasp . build/soak fuzz/corpus build-fuzz/corpus --per-target "${BEAMGRASP_SOAK_INPUTS:-30}"
