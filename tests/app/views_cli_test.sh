#!/bin/bash
# The README's first way to use a real rig, as a new user follows it, with the simulated workcell
# standing in for the arm (examples/views/visit_poses.py): beamgrasp views (the overview pose),
# the overview taken, beamgrasp views --overview (the 9 views and the sweep), the poses visited and
# the capture written, beamgrasp plan. The plan's grasp must match the object (a hex nut 30 mm
# across its flats); bad input exits as documented.
# Usage: views_cli_test.sh BEAMGRASP PYTHON MODULE_DIR SOURCE WORKDIR
set -u
BG=$1 PY=$2 MOD=$3 SRC=$4 W=$5
rm -rf "$W" && mkdir -p "$W" && cd "$W"
export PYTHONPATH="$MOD${PYTHONPATH:+:$PYTHONPATH}"
fail() { echo "FAIL: $*"; exit 1; }
json() { "$PY" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
VISIT="$PY $SRC/examples/views/visit_poses.py"

"$BG" calibrate --robot sim --seed 1 --out cal.json > cal.log 2>&1 || fail "calibrate: $(tail -3 cal.log)"
for seed in 3 4; do
  for pose in flat tilted; do
    d=$pose-$seed
    "$BG" views --calibration cal.json --out $d-overview.json > $d.log 2>&1 || fail "views (overview): $(tail -3 $d.log)"
    [ "$(json $d-overview.json 'd["format"] + " " + str(len(d["poses"])) + " " + d["poses"][0]["name"]')" = "views/1 1 overview" ] \
      || fail "$d: the overview plan"
    $VISIT $d-overview.json --out $d --pose $pose --seed $seed >> $d.log 2>&1 || fail "$d: visiting the overview: $(tail -3 $d.log)"
    "$BG" views --calibration cal.json --overview $d/overview.png --out $d-views.json >> $d.log 2>&1 \
      || fail "$d: views: $(tail -3 $d.log)"
    # Every pose with its tool, flange and camera poses, the views first, then the sweep.
    "$PY" - $d-views.json <<'PYEOF' || fail "$d: views.json"
import json, sys
import numpy as np
v = json.load(open(sys.argv[1]))
roles = [p["role"] for p in v["poses"]]
assert roles[:9] == ["view"] * 9 and roles[9] == "laser start" and roles[-1] == "laser end", roles
assert all(r == "laser frame" for r in roles[10:-1])
cal = json.load(open(v["calibration"]))
rw = np.array(cal["robot_from_world"]).reshape(4, 4)
for p in v["poses"]:
    rt, wt = (np.array(p[k]).reshape(4, 4) for k in ("robot_from_tool", "world_from_tool"))
    assert np.abs(rw @ wt - rt).max() < 1e-9
    assert np.abs(np.array(p["robot_from_flange"]).reshape(4, 4) @ np.array(cal["flange_from_tool"]).reshape(4, 4) - rt).max() < 1e-9
assert v["capture"]["format"] == "capture/1" and v["laser_sweep"]["speed_mm_s"] == 30
PYEOF
    $VISIT $d-views.json --out $d --pose $pose --seed $seed >> $d.log 2>&1 || fail "$d: visiting the views: $(tail -3 $d.log)"
    "$PY" "$SRC/tools/check_capture.py" $d > /dev/null || fail "$d: the capture breaks the spec"
    "$BG" plan $d --out $d-result >> $d.log 2>&1 || fail "$d: plan: $(tail -3 $d.log)"
    w=$(json $d-result/grasp.json 'd["grasp"]["width"]')
    "$PY" -c "import sys; sys.exit(0 if 28.5 <= $w <= 33.5 else 1)" || fail "$d: a grasp $w mm wide on a 30 mm nut"
    # Looking again: the next-best views for this capture, visited and added to it, planned again.
    if [ $seed = 3 ]; then
      n0=$(json $d/capture.json 'len(d["views"]) + len(d["laser"]["frames"])')
      "$BG" views --calibration cal.json --capture $d --out $d-extra.json >> $d.log 2>&1 || fail "$d: views --capture: $(tail -3 $d.log)"
      [ "$(json $d-extra.json 'd["step"]')" = extra ] || fail "$d: the extra plan's step"
      $VISIT $d-extra.json --out $d --pose $pose --seed $seed >> $d.log 2>&1 || fail "$d: visiting the extra views: $(tail -3 $d.log)"
      n1=$(json $d/capture.json 'len(d["views"]) + len(d["laser"]["frames"])')
      [ "$n1" -gt "$n0" ] || fail "$d: no extra views or frames were added ($n0 -> $n1)"
      "$PY" "$SRC/tools/check_capture.py" $d > /dev/null || fail "$d: the capture with extra views breaks the spec"
      "$BG" plan $d --out $d-result2 >> $d.log 2>&1 || fail "$d: plan after the extra views: $(tail -3 $d.log)"
      w=$(json $d-result2/grasp.json 'd["grasp"]["width"]')
      "$PY" -c "import sys; sys.exit(0 if 28.5 <= $w <= 33.5 else 1)" || fail "$d: after extra views, a grasp $w mm wide"
    fi
  done
done

# Bad input: an overview with no object exits 3, a missing file 1, a wrong-size image 1.
"$PY" -c "import beamgrasp, numpy as np; beamgrasp.write_png('black.png', np.zeros((480, 640), np.uint8)); beamgrasp.write_png('small.png', np.zeros((48, 64), np.uint8))"
"$BG" views --calibration cal.json --overview black.png --out x.json > bad.log 2>&1
[ $? -eq 3 ] || fail "an empty overview must exit 3"
grep -q "no object edges" bad.log || fail "an empty overview: not said"
"$BG" views --calibration cal.json --overview missing.png --out x.json > bad.log 2>&1
[ $? -eq 1 ] || fail "a missing overview must exit 1"
"$BG" views --calibration cal.json --overview small.png --out x.json > bad.log 2>&1
[ $? -eq 1 ] || fail "a wrong-size overview must exit 1"
grep -q "small.png" bad.log || fail "a wrong-size overview: the file not named"
[ ! -e x.json ] || fail "a failed views run left x.json"
"$BG" views --out x.json > bad.log 2>&1
[ $? -eq 2 ] || fail "views without --calibration must exit 2"
"$BG" views --calibration cal.json --overview black.png --capture flat-3 --out x.json > bad.log 2>&1
[ $? -eq 2 ] || fail "views with both --overview and --capture must exit 2"
echo "views CLI: all checks passed"
