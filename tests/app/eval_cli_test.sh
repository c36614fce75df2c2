#!/bin/bash
# beamgrasp eval end to end: a small grid (6 runs: the nut, the bracket and a cylinder, flat and
# tilted, at a real arm's errors, calibrated once on the simulated rig) must all be held, judged
# by physics; its outputs; a re-run gives the same results; bad usage and input.
# Usage: eval_cli_test.sh BEAMGRASP WORKDIR
set -u
BG=$1 W=$2
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }

"$BG" eval --objects hexnut,bracket,cylinder --poses flat,tilted --seeds 1 --error-levels 1 --out "$W/ev" \
  --min-success 1.0 > "$W/ev.log" 2>&1
rc=$?
[ $rc -eq 0 ] || fail "eval exited $rc: $(tail -30 "$W/ev.log")"
for f in results.jsonl summary.md success.png calibration.json; do [ -s "$W/ev/$f" ] || fail "no $f"; done
[ "$(wc -l < "$W/ev/results.jsonl")" -eq 6 ] || fail "results.jsonl has $(wc -l < "$W/ev/results.jsonl") lines, expected 6"
python3 - "$W/ev/results.jsonl" <<'PY' || fail "results.jsonl content"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
for r in rows:
    assert r["success"] is True, r
    assert r["truth"]["physics"] is True, r
    assert r["model"]["iou"] > 0.3, r
    # Never narrower than the part by more than the model's stated error, nor wider by more.
    assert r["planned_width_mm"] >= r["true_width_mm"] - r["stated_width_error_mm"], r
    assert r["planned_width_mm"] <= r["true_width_mm"] + r["stated_width_error_mm"], r
    assert r["cycle_s"] > 5, r
    # The patches follow the faces: every run has restable faces, one at least covered by one patch.
    f = r["faces"]
    assert f["restable_seen"] >= 1 and f["covered_by_one_patch"] >= 1, r
    # What the pads rest on: a share, and somewhere in the grid the laser saw some of them.
    assert 0 <= r["pad_laser_share_min"] <= 1, r
    # The robot's time by stage adds up to the cycle's; fixed views take no extras.
    assert r["stage_robot_s"]["pick"] > 0 and abs(sum(r["stage_robot_s"].values()) - r["cycle_s"]) < 1e-6, r
    assert "extra_views" not in r, r
    # The width interval the pick judged the stop against holds the part's true width, and the
    # open fingers stood above the table when the jaws closed.
    lo, hi = r["accepted_width_mm"]
    assert lo <= r["closed_true_width_mm"] <= hi and r["width_in_interval"] is True, r
    assert lo <= r["planned_width_mm"] - r["stated_width_error_mm"] + 1e-9, r
    assert r["fingers_clear_of_table"] is True and r["lowest_finger_mm"] >= 0, r
    # The arm of the part's weight about the held grasp's closing line: these parts are held
    # near their centre (a lever of a few mm, never the far end of the bracket's L).
    assert 0 <= r["gravity_lever_mm"] < 15, r
assert max(r["pad_laser_share_min"] for r in rows) > 0, rows
# Most faces over the grid (a rate: a single run's share swings with the pose; measured over the
# 36-run level-1 grid, 97 of 136 faces with the contour carve and 95 with the lattice).
assert 2 * sum(r["faces"]["covered_by_one_patch"] for r in rows) >= sum(r["faces"]["restable_seen"] for r in rows), rows
PY
grep -q "Wilson 95%" "$W/ev/summary.md" || fail "summary has no Wilson interval"
grep -q "Patches follow faces: " "$W/ev/summary.md" || fail "summary has no face coverage"
grep -q "Pads on observed surface: " "$W/ev/summary.md" || fail "summary has no pad evidence"
grep -q "The width interval .* in 6 of 6 runs whose jaws closed" "$W/ev/summary.md" || fail "summary has no width interval"
grep -q "| all | 6/6 | 100.0%" "$W/ev/summary.md" || fail "summary total: $(grep '| all' "$W/ev/summary.md")"
python3 -c "import sys; d=open(sys.argv[1],'rb').read(8); sys.exit(d != b'\x89PNG\r\n\x1a\n')" "$W/ev/success.png" || fail "success.png is no PNG"
# One error level: a bar per object and one for all (app/success_plot.cpp), the picture as tall as
# its four rows need: 50 + 4 x 24 + 40 px.
python3 - "$W/ev/success.png" <<'PY' || fail "success.png is not the bar chart of 3 objects and all"
import struct, sys
w, h = struct.unpack(">II", open(sys.argv[1], "rb").read(24)[16:24])
assert (w, h) == (760, 186), (w, h)
PY

# The same arguments give the same results (times aside), here with one job instead of two.
"$BG" eval --objects hexnut --poses tilted --seeds 1 --error-levels 1 --calibration "$W/ev/calibration.json" \
  --jobs 1 --out "$W/again" > "$W/again.log" 2>&1 || fail "re-run: $(tail -5 "$W/again.log")"
python3 - "$W/ev/results.jsonl" "$W/again/results.jsonl" <<'PY' || fail "a re-run differs"
import json, sys
strip = lambda r: {k: v for k, v in r.items() if k not in ("host_ms", "stage_host_ms")}
a = [strip(json.loads(l)) for l in open(sys.argv[1])]
b = [strip(json.loads(l)) for l in open(sys.argv[2])]
match = [r for r in a if r["object"] == "hexnut" and r["pose"] == "tilted"]
assert match == b, (match, b)
PY

# --views auto: the run records the extras it took and their price, and took no more arm time
# against the same run with fixed views than the price said (within 10 s).
"$BG" eval --objects hexnut --poses flat --seeds 1 --error-levels 1 --calibration "$W/ev/calibration.json" \
  --views auto --min-success 1.0 --out "$W/auto" > "$W/auto.log" 2>&1 || fail "--views auto: $(tail -5 "$W/auto.log")"
python3 - "$W/ev/results.jsonl" "$W/auto/results.jsonl" <<'PY' || fail "--views auto's record"
import json, sys
fixed = [r for r in map(json.loads, open(sys.argv[1])) if r["object"] == "hexnut" and r["pose"] == "flat"][0]
auto = json.loads(open(sys.argv[2]).readline())
x = auto["extra_views"]
assert 1 <= x["taken"] <= 6 and 0 < x["priced_s"] <= 10, x
assert auto["stage_robot_s"]["extra views"] > 0, auto
added = auto["cycle_s"] - fixed["cycle_s"]
assert 0 < added <= x["priced_s"] + 0.05, (added, x)
PY

# The lattice carve (the contour carve is the default), a silhouette margin and the surface on the
# silhouettes, as options: the run holds, and the summary's command line names them.
"$BG" eval --objects hexnut --poses flat --seeds 1 --error-levels 1 --calibration "$W/ev/calibration.json" \
  --carve lattice --silhouette-margin 1 --surface silhouettes --min-success 1.0 --out "$W/lattice" \
  > "$W/lattice.log" 2>&1 || fail "--carve lattice: $(tail -5 "$W/lattice.log")"
grep -q -- "--silhouette-margin 1 --carve lattice --surface silhouettes" "$W/lattice/summary.md" \
  || fail "summary does not name --carve and --surface: $(grep -m1 -- --seeds "$W/lattice/summary.md")"

# Bad usage (exit 2) and bad input (exit 1), each named.
"$BG" eval --carve voxels --out "$W/bad" > "$W/b0.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q -- "--carve" "$W/b0.log" || fail "--carve voxels: exit $rc"
"$BG" eval --seeds x --out "$W/bad" > "$W/b1.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q -- "--seeds" "$W/b1.log" || fail "--seeds x: exit $rc"
"$BG" eval --poses sideways --out "$W/bad" > "$W/b2.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q -- "--poses" "$W/b2.log" || fail "--poses sideways: exit $rc"
"$BG" eval --objects "$W/missing.ply" --out "$W/bad" > "$W/b3.log" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "missing.ply" "$W/b3.log" || fail "a missing mesh: exit $rc $(cat "$W/b3.log")"
# 'household' is the nine household-like objects (robot/sim/household_set.hpp): 9 x 3 poses x 2
# levels x 2000 seeds is over the limit, and the message counts them.
"$BG" eval --objects household --poses flat,tilted,random --error-levels 1,3 --seeds 1-2000 --out "$W/bad" \
  > "$W/b5.log" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "108000 runs, over the limit" "$W/b5.log" || fail "household x 2000 seeds: exit $rc $(cat "$W/b5.log")"
mkdir -p "$W/precious" && echo keep > "$W/precious/notes.txt"
"$BG" eval --objects hexnut --seeds 1 --out "$W/precious" > "$W/b4.log" 2>&1; rc=$?
[ $rc -eq 1 ] && [ -e "$W/precious/notes.txt" ] || fail "an existing non-eval folder: exit $rc"
[ ! -e "$W/bad" ] || fail "a refused eval left its output folder"
echo "eval CLI: all checks passed"
