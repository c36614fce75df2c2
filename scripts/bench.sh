#!/usr/bin/env bash
# Builds in Release and runs the benchmark suite; JSON goes to bench.json (or the path given).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bench/beamgrasp_bench --benchmark_out="${1:-bench.json}" --benchmark_out_format=json
