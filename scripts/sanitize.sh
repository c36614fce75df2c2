#!/usr/bin/env bash
# The sanitizer subset (tests/CMakeLists.txt: beamgrasp_sanitize_tests): the kernels, the readers,
# the serial driver, one model and plan, built with ASan + UBSan (clang, build-fuzz/) and run.
# Any sanitizer report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure-sanitized.sh
cmake --build build-fuzz -j"$(nproc)" --target beamgrasp_sanitize_tests >> build-fuzz.log 2>&1 || { tail -50 build-fuzz.log; exit 1; }
LSAN_OPTIONS=suppressions=fuzz/lsan.supp ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  build-fuzz/tests/beamgrasp_sanitize_tests --gtest_brief=1
echo "sanitizer subset: clean"
