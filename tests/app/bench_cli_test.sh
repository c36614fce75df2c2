#!/bin/bash
# beamgrasp bench compares each object with the paper's own time (Table 1: 2.18 s for the hex nut,
# 3.74 s for the bracket) and any other object with none; --paper-seconds overrides.
# Usage: bench_cli_test.sh BEAMGRASP SOURCE_DIR WORKDIR
set -u
BG=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }
"$BG" bench "$SRC/datasets/hexnut-flat" --runs 1 > "$W/nut.txt" 2>&1 || fail "bench on the nut: $(cat "$W/nut.txt")"
grep -q "the paper's 2.18 s" "$W/nut.txt" || fail "the nut was not compared with 2.18 s: $(cat "$W/nut.txt")"
"$BG" bench "$SRC/datasets/bracket-tilted/" --runs 1 > "$W/bracket.txt" 2>&1 || fail "bench on the bracket"
grep -q "the paper's 3.74 s" "$W/bracket.txt" || fail "the bracket was not compared with 3.74 s: $(cat "$W/bracket.txt")"
cp -r "$SRC/datasets/hexnut-flat" "$W/some-object"
"$BG" bench "$W/some-object" --runs 1 > "$W/other.txt" 2>&1 || fail "bench on another object"
grep -q "no paper time for this object" "$W/other.txt" || fail "another object was given a paper time: $(cat "$W/other.txt")"
"$BG" bench "$W/some-object" --runs 1 --paper-seconds 3 > "$W/given.txt" 2>&1 || fail "bench --paper-seconds"
grep -q "the paper's 3.00 s" "$W/given.txt" || fail "--paper-seconds was not used: $(cat "$W/given.txt")"
# --json: one object on stdout, every stage's spread ordered, the ratios from the total's median.
"$BG" bench "$SRC/datasets/bracket-tilted" --runs 3 --carve contour --json > "$W/bench.json" 2> "$W/bench.err" \
  || fail "bench --json: $(cat "$W/bench.err")"
python3 - "$W/bench.json" <<'PY' || fail "bench --json: $(cat "$W/bench.json")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["runs"] == 3 and j["carve"] == "contour" and j["beam_mm"] == 2, j
for name in ("silhouettes", "carve", "laser", "combine", "plan", "total"):
    s = j["stages_ms"][name]
    assert 0 <= s["min"] <= s["q1"] <= s["median"] <= s["q3"] <= s["max"], (name, s)
assert j["stages_ms"]["total"]["median"] > 0
assert abs(j["x_paper"] - 3740.0 / j["stages_ms"]["total"]["median"]) < 1e-6 * j["x_paper"], j
assert abs(j["x_budget_4s"] - 4000.0 / j["stages_ms"]["total"]["median"]) < 1e-6 * j["x_budget_4s"], j
PY
echo "bench CLI: all checks passed"
