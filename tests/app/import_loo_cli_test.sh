#!/bin/bash
# beamgrasp import, loo and model --debug end to end on the Middlebury dino (real photographs in
# ../shared/data; skipped, saying so, where they are absent), then bad usage and input.
# Usage: import_loo_cli_test.sh BEAMGRASP SOURCE_DIR WORKDIR
set -u
BG=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }
DINO="$SRC/../shared/data/middlebury-dinoSparseRing"

# Bad input: a missing folder names it (exit 1); an unknown format is bad usage (exit 2).
"$BG" import middlebury "$W/nowhere" --out "$W/x" > "$W/bad.log" 2>&1
rc=$?; [ $rc -eq 1 ] || fail "missing folder (exit $rc)"
grep -q "nowhere" "$W/bad.log" || fail "the message does not name the folder: $(cat "$W/bad.log")"
"$BG" import voxels "$W" --out "$W/x" > /dev/null 2>&1
rc=$?; [ $rc -eq 2 ] || fail "unknown format should be bad usage (exit $rc)"
[ ! -e "$W/x" ] || fail "a failed import left an output folder"

if [ ! -d "$DINO" ]; then
  echo "SKIP: no ../shared/data/middlebury-dinoSparseRing here; the real-set part of this test did not run"
  exit 77  # ctest's SKIP_RETURN_CODE: reported as skipped, not passed
fi
"$BG" import middlebury "$DINO" --out "$W/dino" --leave-out dinoSR0003 > "$W/import.log" 2>&1 || fail "import: $(cat "$W/import.log")"
grep -q "14 views" "$W/import.log" || fail "import summary: $(cat "$W/import.log")"
[ -s "$W/dino/truth/held_out.json" ] && [ -s "$W/dino/truth/held_out/dinoSR0003.png" ] || fail "no held-out view under truth/"
python3 - "$W/dino/capture.json" <<'PY' || fail "capture.json"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["format"] == "capture/1" and c["outside_image"] == "keep" and len(c["views"]) == 14, c.keys()
assert all(not v["image"].startswith("truth") for v in c["views"])
PY
"$BG" loo "$W/dino" --view 4 --json > "$W/loo.json" 2> "$W/loo.err" || fail "loo: $(cat "$W/loo.err")"
python3 - "$W/loo.json" <<'PY' || fail "loo json: $(cat "$W/loo.json")"
import json, sys
j = json.load(open(sys.argv[1]))
assert len(j["views"]) == 1 and j["views"][0]["view"] == 4, j
assert j["views"][0]["iou"] > 0.85, j
assert len(j["held_out"]) == 1 and j["held_out"][0]["name"] == "dinoSR0003.png", j
assert j["held_out"][0]["iou"] > 0.85, j
PY
"$BG" loo "$W/dino" --view 4 --min-median 0.999 > /dev/null 2>&1
rc=$?; [ $rc -eq 3 ] || fail "--min-median above the median should exit 3 (exit $rc)"
"$BG" model "$W/dino" --out "$W/model" --debug "$W/debug" > "$W/model.log" 2>&1 || fail "model --debug: $(cat "$W/model.log")"
[ "$(ls "$W/debug/views" | wc -l)" -eq 15 ] || fail "debug views: $(ls "$W/debug/views")"
[ -s "$W/debug/views/held_out_dinoSR0003.png" ] || fail "no held-out debug picture"
echo "PASS"
