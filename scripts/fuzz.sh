#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz/ and runs each for SECONDS
# (default 60) from its seed corpus in fuzz/corpus/. Exits non-zero on any finding; the reproducer
# is kept under fuzz/findings/ (replay it: build-fuzz/fuzz/fuzz_TARGET fuzz/findings/FILE).
# BEAMGRASP_FUZZ_SEED (default 1) seeds libFuzzer's mutations, so a run can be repeated.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2; }
bash scripts/install-deps.sh
targets=(capture_json config_readers image_mesh rapl)
bash scripts/configure-sanitized.sh
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}" >> build-fuzz.log 2>&1 || { tail -50 build-fuzz.log; exit 1; }
mkdir -p fuzz/findings
status=0
for t in "${targets[@]}"; do
  work=build-fuzz/corpus/$t
  mkdir -p "$work"
  log=build-fuzz/fuzz-$t.log
  # Leaks are findings too; a single input may take at most 10 s and 2 GB.
  if LSAN_OPTIONS=suppressions=fuzz/lsan.supp ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
     build-fuzz/fuzz/fuzz_$t -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
       -seed="${BEAMGRASP_FUZZ_SEED:-1}" -artifact_prefix="fuzz/findings/$t-" -print_final_stats=1 \
       "$work" "fuzz/corpus/$t" > "$log" 2>&1; then
    runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
    echo "fuzz_$t: clean for ${seconds} s, $runs inputs"
  else
    echo "fuzz_$t: FINDING (reproducer under fuzz/findings/$t-*); last lines of $log:"
    tail -30 "$log"
    status=1
  fi
done
exit $status
