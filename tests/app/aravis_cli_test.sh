#!/bin/bash
# GenICam cameras through Aravis: the simulated cycle takes every frame from an in-process fake GigE
# Vision camera on the loopback (--camera aravis:fake), picks, and plans exactly the grasp the
# rendered camera gives in process (the frames cross the stack unchanged); a camera that is not
# there is a robot error (exit 5) naming it; --robot sim takes no other Aravis camera (exit 2).
# Usage: aravis_cli_test.sh BEAMGRASP PYTHON SOURCE WORKDIR
set -u
BG=$1 PY=$2 SRC=$3 W=$4
rm -rf "$W" && mkdir -p "$W" && cd "$W"
fail() { echo "FAIL: $*"; exit 1; }
"$BG" calibrate --robot sim --seed 1 --out cal.json > cal.log 2>&1 || fail "calibrate: $(tail -3 cal.log)"
for seed in 3 5; do
  "$BG" run --robot sim --object bracket --pose tilted --seed $seed --calibration cal.json --out sim$seed > sim$seed.log 2>&1 \
    || fail "sim run $seed: $(tail -5 sim$seed.log)"
  "$BG" run --robot sim --object bracket --pose tilted --seed $seed --calibration cal.json --camera aravis:fake \
    --out gige$seed > gige$seed.log 2>&1 || fail "aravis run $seed: $(tail -8 gige$seed.log)"
  grep -q "camera: Aravis-Fake-.* over GigE Vision at 127.0.0.1, RGB8" gige$seed.log || fail "run $seed: the GigE camera not said"
  grep -qx "pick: held" gige$seed.log || fail "aravis run $seed: not held"
  "$PY" - sim$seed/grasp.json gige$seed/grasp.json <<'PYEOF' || fail "run $seed: the grasps differ"
import json, sys
a, b = (json.load(open(p))["grasp"] for p in sys.argv[1:3])
sys.exit(0 if max(abs(x - y) for x, y in zip(a["world_from_tool"] + [a["width"]], b["world_from_tool"] + [b["width"]])) <= 1e-6 else 1)
PYEOF
done
"$BG" run --robot "bridge:$PY $SRC/tests/robot/fake_bridge.py" --calibration cal.json --camera aravis:NoSuchCamera-0 \
  > missing.log 2>&1
[ $? -eq 5 ] || fail "a missing camera must exit 5: $(tail -3 missing.log)"
grep -q "aravis:NoSuchCamera-0.*no such camera" missing.log || fail "a missing camera: not named: $(tail -3 missing.log)"
"$BG" run --robot sim --camera aravis:Basler-1 > wrong.log 2>&1
[ $? -eq 2 ] || fail "--robot sim with a real camera's name must exit 2"
echo "aravis CLI: all checks passed"
