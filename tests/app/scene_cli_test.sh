#!/bin/bash
# Several objects on the simulated table, from the command line: `run --objects` clears a table of
# two parts, run.json and the per-attempt folders say what each
# attempt modelled and held; bad usage; `eval --scene-size` reports the clearance rate, and a draw
# of objects the disc cannot hold as not laid out.
# Usage: scene_cli_test.sh BEAMGRASP WORKDIR
set -u
BG=$1 W=$2
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

"$BG" calibrate --robot sim --seed 1 --out "$W/cal.json" > "$W/cal.log" 2>&1 || fail "calibrate: $(tail -3 "$W/cal.log")"

# 1. Two parts apart: cleared (exit 0), each attempt held one of them, each attempt's folder kept.
"$BG" run --robot sim --objects tall-box,cylinder --seed 1 --calibration "$W/cal.json" --out "$W/two" \
  --debug "$W/two-debug" > "$W/two.log" 2>&1
rc=$?
[ $rc -eq 0 ] || fail "two objects: exit $rc: $(tail -5 "$W/two.log")"
grep -q "^table: cleared, 2 objects" "$W/two.log" || fail "two objects: no 'cleared' line: $(tail -3 "$W/two.log")"
[ "$(json "$W/two/run.json" 'd["format"]')" = scene-run/1 ] || fail "run.json format"
[ "$(json "$W/two/run.json" 'd["cleared"]')" = True ] || fail "run.json: not cleared"
[ "$(json "$W/two/run.json" 'd["picked"]')" = 2 ] || fail "run.json: picked"
[ "$(json "$W/two/run.json" 'sorted(a["true_object"] for a in d["attempts"] if a["held"])')" = "['cylinder', 'tall-box']" ] ||
  fail "run.json: the held objects are not the two placed"
[ "$(json "$W/two/run.json" 'len(d["attempts"][0]["modelled"])')" = 2 ] || fail "attempt 1 did not model two objects"
[ "$(json "$W/two/run.json" 'all(o["status"] == "confirmed" for o in d["attempts"][0]["modelled"])')" = True ] ||
  fail "attempt 1: an object not confirmed by the laser"
for f in attempts/01/capture/capture.json attempts/01/capture/truth/objects/00.ply attempts/01/capture/truth/objects/01.ply \
         attempts/01/model.ply attempts/01/objects/00.ply attempts/01/objects/01.ply attempts/02/capture/capture.json; do
  [ -e "$W/two/$f" ] || fail "two objects: no $f"
done
[ "$(json "$W/two/attempts/01/capture/capture.json" 'len(d["truth"]["objects"])')" = 2 ] || fail "capture.json truth.objects"
# --debug: a picture of each view of each attempt (nine views and the overview), and what they show.
for f in pictures.txt 01-00.png 01-09.png 02-00.png; do
  [ -e "$W/two-debug/$f" ] || fail "--debug: no $f"
done
# The capture written for attempt 1 reads back, truth and all.
"$BG" model "$W/two/attempts/01/capture" --out "$W/two-model" > "$W/two-model.log" 2>&1 ||
  fail "model of attempt 1's capture: $(tail -3 "$W/two-model.log")"

# 2. Bad usage: --objects is simulated only, and takes 2 to 5 names.
"$BG" run --robot serial:/dev/null --objects box,cylinder --calibration "$W/cal.json" > "$W/bad1.log" 2>&1
[ $? -eq 2 ] || fail "--objects with a serial robot: expected exit 2"
grep -q -- "--objects" "$W/bad1.log" || fail "--objects with a serial robot: the message does not name --objects"
"$BG" run --robot sim --objects box > "$W/bad2.log" 2>&1
[ $? -eq 2 ] || fail "--objects with one name: expected exit 2"
"$BG" run --robot sim --objects box,no-such-object --calibration "$W/cal.json" > "$W/bad3.log" 2>&1
[ $? -eq 1 ] || fail "--objects with an unknown name: expected exit 1"
grep -q "no-such-object" "$W/bad3.log" || fail "unknown object: the message does not name it"

# 3. eval over scenes: two scenes of two objects, results.jsonl a line per scene, summary.md the rate.
"$BG" eval --objects box,tall-box,cylinder,hex-prism --scene-size 2 --scenes 2 --error-levels 1 \
  --calibration "$W/cal.json" --out "$W/eval" > "$W/eval.log" 2>&1 || fail "eval --scene-size: $(tail -5 "$W/eval.log")"
[ "$(wc -l < "$W/eval/results.jsonl")" -eq 2 ] || fail "results.jsonl: expected 2 scenes"
python3 - "$W/eval/results.jsonl" <<'EOF' || fail "results.jsonl fields"
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    for k in ("cleared", "attempts", "objects", "picked", "per_attempt"):
        assert k in r, k
    assert r["scene_size"] == 2 and len(r["objects"]) == 2
    assert all("verdict" in a for a in r["per_attempt"])
EOF
grep -q "| objects | scenes | cleared |" "$W/eval/summary.md" || fail "summary.md: no clearance table"
# 4. A draw of objects the disc cannot hold (two 130 mm plates) is reported as not laid out, not
# counted, and does not stop the grid: alone, the eval says so and exits 1.
python3 - "$W" <<'EOF' || fail "could not write the plates"
import sys
def box(path, sx, sy, sz):
    v = [(x, y, z) for z in (0, sz) for y in (-sy / 2, sy / 2) for x in (-sx / 2, sx / 2)]
    f = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4), (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    with open(path, "w") as o:
        o.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n")
        o.write("element face 12\nproperty list uchar int vertex_indices\nend_header\n")
        for p in v: o.write("%g %g %g\n" % p)
        for t in f: o.write("3 %d %d %d\n" % t)
box(sys.argv[1] + "/wide-a.ply", 130, 130, 6)
box(sys.argv[1] + "/wide-b.ply", 130, 130, 6)
EOF
"$BG" eval --objects "$W/wide-a.ply,$W/wide-b.ply" --scene-size 2 --scenes 2 --error-levels 1 \
  --calibration "$W/cal.json" --out "$W/unlaid" > "$W/unlaid.log" 2>&1
[ $? -eq 1 ] || fail "eval of scenes no layout fits: expected exit 1: $(tail -5 "$W/unlaid.log")"
grep -q "could not be laid out" "$W/unlaid.log" || fail "eval of scenes no layout fits: no message"
python3 - "$W/unlaid/results.jsonl" <<'EOF' || fail "unlaid results.jsonl"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 2, rows
for r in rows:
    assert r["laid_out"] is False and r["cleared"] is False and r["reason"].startswith("not laid out"), r
EOF
grep -q "Scenes not laid out" "$W/unlaid/summary.md" || fail "summary.md: the scenes not laid out are not listed"
echo "scene CLI: ok"
