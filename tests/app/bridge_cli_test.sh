#!/bin/bash
# beamgrasp run over a robot bridge (docs/robot-bridge.md): the reference bridge serving the
# simulated workcell gives the same grasp as --robot sim for the same seed (over stdin/stdout and
# over TCP), with the bridge's physics verdict in run.json; a bridge that dies, refuses or hangs
# ends in exit 5 with the stop's confirmation said; bad usage exits 2.
# Usage: bridge_cli_test.sh BEAMGRASP PYTHON MODULE_DIR SOURCE WORKDIR
set -u
BG=$1 PY=$2 MOD=$3 SRC=$4 W=$5
rm -rf "$W" && mkdir -p "$W"
export PYTHONPATH="$MOD${PYTHONPATH:+:$PYTHONPATH}"
fail() { echo "FAIL: $*"; exit 1; }
json() { "$PY" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
BRIDGE="$PY $SRC/examples/bridge/sim_bridge.py"
FAKE="$PY $SRC/tests/robot/fake_bridge.py"

"$BG" calibrate --robot sim --seed 1 --out "$W/cal.json" > "$W/cal.log" 2>&1 || fail "calibrate: $(tail -3 "$W/cal.log")"
# Calibration over the bridge (the board on its table) gives the simulated rig's calibration.
"$BG" calibrate --robot "bridge:$BRIDGE --board --seed 1" --out "$W/cal-bridge.json" > "$W/cal-bridge.log" 2>&1 \
  || fail "calibrate over the bridge: $(tail -3 "$W/cal-bridge.log")"
"$PY" - "$W/cal.json" "$W/cal-bridge.json" <<'PYEOF' || fail "the bridge's calibration differs from the simulated rig's"
import json, sys
def flat(d):
    if isinstance(d, dict):
        for v in d.values(): yield from flat(v)
    elif isinstance(d, list):
        for v in d: yield from flat(v)
    elif isinstance(d, (int, float)) and not isinstance(d, bool): yield d
a, b = (list(flat(json.load(open(p)))) for p in sys.argv[1:3])
sys.exit(0 if len(a) == len(b) and max(abs(x - y) for x, y in zip(a, b)) <= 1e-6 else 1)
PYEOF

# 1. The same cycle in process and over the bridge: the same grasp to 1e-6, both held.
same_grasp() {  # A B: grasp.world_from_tool and width equal to 1e-6
  "$PY" - "$1" "$2" <<'PYEOF' || fail "grasps differ: $1 vs $2"
import json, sys
a, b = (json.load(open(p))["grasp"] for p in sys.argv[1:3])
d = max(abs(x - y) for x, y in zip(a["world_from_tool"] + [a["width"]], b["world_from_tool"] + [b["width"]]))
print(f"largest difference {d:.3g}")
sys.exit(0 if d <= 1e-6 else 1)
PYEOF
}
"$BG" run --robot sim --object hexnut --pose tilted --seed 3 --calibration "$W/cal.json" --out "$W/sim" > "$W/sim.log" 2>&1 \
  || fail "sim run: $(tail -5 "$W/sim.log")"
"$BG" run --robot "bridge:$BRIDGE --object hexnut --pose tilted --seed 3" --seed 3 --calibration "$W/cal.json" \
  --out "$W/bridge" > "$W/bridge.log" 2>&1
rc=$?
[ $rc -eq 0 ] || fail "bridge run exited $rc: $(tail -8 "$W/bridge.log")"
same_grasp "$W/sim/grasp.json" "$W/bridge/grasp.json"
grep -qx "pick: held" "$W/bridge.log" || fail "bridge run: no 'pick: held'"
[ "$(json "$W/bridge/run.json" 'd["pick"]["truth"]["physics"]')" = True ] || fail "bridge run.json: no physics verdict"
grep -q "bridge: sim_bridge.py" "$W/bridge.log" || fail "bridge run: the bridge's hello not logged"
"$PY" "$SRC/tools/check_capture.py" "$W/bridge/capture" > /dev/null || fail "the bridge run's capture breaks the spec"

# 2. Over TCP, with frames as files instead of inline PNG.
PORT=$(( 30000 + RANDOM % 20000 ))
$BRIDGE --object hexnut --pose tilted --seed 3 --listen $PORT --images "$W/frames" 2> "$W/tcp-bridge.err" &
BPID=$!
for _ in $(seq 100); do grep -q listening "$W/tcp-bridge.err" && break; sleep 0.1; done
"$BG" run --robot "bridge:tcp://127.0.0.1:$PORT" --seed 3 --calibration "$W/cal.json" --out "$W/tcp" > "$W/tcp.log" 2>&1
rc=$?
wait $BPID
[ $rc -eq 0 ] || fail "tcp bridge run exited $rc: $(tail -8 "$W/tcp.log")"
same_grasp "$W/sim/grasp.json" "$W/tcp/grasp.json"
[ "$(ls "$W/frames" | wc -l)" -gt 50 ] || fail "the tcp bridge wrote no frame files"

# 3. Faults end in exit 5, naming the request, with the stop's confirmation said.
fault() {  # NAME EXPECTED-STOP-WORDS FAKE-ARGS...
  local name=$1 words=$2
  shift 2
  timeout 120 "$BG" run --robot "bridge:$FAKE $*" --calibration "$W/cal.json" > "$W/$name.log" 2>&1
  local rc=$?
  [ $rc -eq 5 ] || fail "$name: exit $rc, expected 5: $(tail -5 "$W/$name.log")"
  grep -q "$words" "$W/$name.log" || fail "$name: no '$words': $(tail -5 "$W/$name.log")"
}
fault dies "stop NOT confirmed" --fault die --on move_to
grep -q "exited with status 7" "$W/dies.log" || fail "dies: the exit status not given"
fault refuses "stop confirmed" --fault refuse --on move_to --code unreachable
grep -q "joint 3 would pass its limit" "$W/refuses.log" || fail "refuses: the bridge's reason not given"
fault garbage "stop confirmed" --fault garbage --on laser
fault no-stop "stop NOT confirmed" --fault refuse --on move_to --code fault --no-stop
fault old-protocol "stop confirmed" --protocol 2
grep -q "speaks protocol 2" "$W/old-protocol.log" || fail "old-protocol: not said"

fault image-dies "stop NOT confirmed" --fault die --on image
# A bridge that dies while calibrating: exit 5, the stop said, no calibration file.
timeout 120 "$BG" calibrate --robot "bridge:$FAKE --fault die --on move_to" --out "$W/never.json" > "$W/cal-dies.log" 2>&1
[ $? -eq 5 ] || fail "calibrate over a bridge that dies must exit 5"
grep -q "stop NOT confirmed" "$W/cal-dies.log" || fail "calibrate over a bridge that dies: the stop not said"
[ ! -e "$W/never.json" ] || fail "a failed calibration wrote its file"

# 4. Bad usage.
"$BG" run --robot "bridge:$FAKE" > "$W/nocal.log" 2>&1
[ $? -eq 2 ] || fail "a bridge run without --calibration must exit 2"
"$BG" run --robot bridge: --calibration "$W/cal.json" > "$W/empty.log" 2>&1
[ $? -eq 2 ] || fail "an empty bridge: must exit 2"
echo "bridge CLI: all checks passed"
