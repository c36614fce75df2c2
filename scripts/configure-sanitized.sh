#!/usr/bin/env bash
# Configures build-fuzz/: clang with AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's
# coverage, shared by scripts/fuzz.sh and scripts/sanitize.sh so that the libraries build once.
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBEAMGRASP_FUZZ=ON \
  -DBEAMGRASP_BUILD_BENCH=OFF -DBEAMGRASP_PYTHON=OFF > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
