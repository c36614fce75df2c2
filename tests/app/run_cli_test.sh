#!/bin/bash
# beamgrasp calibrate and run, end to end: the simulated workcell; the same cycle over the serial
# line against the controller emulator (backed by the simulated arm and scene), with the fixed plan
# and with --views auto; a disconnect in the
# middle of the run; bad usage and bad input; calibration over the serial line.
# Usage: run_cli_test.sh BEAMGRASP EMULATOR WORKDIR
set -u
BG=$1 EMU=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# 1. Calibration file from the simulated rig.
"$BG" calibrate --robot sim --out "$W/cal.json" > "$W/cal.log" 2>&1 || fail "calibrate: $(tail -3 "$W/cal.log")"
grep -q "reprojection" "$W/cal.log" || fail "calibrate printed no figures"
[ "$(json "$W/cal.json" 'd["format"]')" = calibration/1 ] || fail "calibration file format"

# 2. The whole cycle on the simulated workcell, kept under --out.
"$BG" run --robot sim --object hexnut --pose flat --seed 1 --calibration "$W/cal.json" --out "$W/sim" > "$W/sim.log" 2>&1
rc=$?
[ $rc -eq 0 ] || fail "sim run exited $rc: $(tail -5 "$W/sim.log")"
for f in capture/capture.json capture/truth/object.ply grasp.json run.json model.ply; do
  [ -e "$W/sim/$f" ] || fail "sim run: no $f"
done
[ "$(json "$W/sim/run.json" 'd["status"]')" = held ] || fail "sim run.json status"
[ "$(json "$W/sim/run.json" 'd["pick"]["held_on_truth"]')" = True ] || fail "sim run: not held on the true object"
[ "$(json "$W/sim/run.json" 'd["pick"]["truth"]["physics"]')" = True ] || fail "sim run: physics says not held"
# One wording: what the cycle knows, and apart from it what the truth says; never both in one line.
grep -qx "pick: held" "$W/sim.log" || fail "no 'pick: held' line: $(tail -3 "$W/sim.log")"
grep -q "^truth: the true object is held (physics: held" "$W/sim.log" || fail "no truth line: $(tail -3 "$W/sim.log")"
! grep -q "NOT HELD (held" "$W/sim.log" || fail "a contradictory outcome line"
[ "$(json "$W/sim/run.json" 'len(d["stages"]) >= 5 and d["motion_s"] > 5')" = True ] || fail "sim run.json stages/motion"
python3 "$(dirname "$0")/../../tools/check_capture.py" "$W/sim/capture" > /dev/null || fail "the run's capture breaks the spec"
# grasp.json says whether the pads rest on observed surface; when not, that the run took no extra views.
[ "$(json "$W/sim/grasp.json" 'd["grasp"]["observation"]["pads_observed"] or "--views fixed" in d["grasp"]["observation"]["why_not"]')" = True ] \
  || fail "sim grasp.json observation: $(json "$W/sim/grasp.json" 'd["grasp"]["observation"]')"

# 3. The same over the serial line, against the emulator on a pseudo-terminal.
"$EMU" --object hexnut --pose flat --seed 1 > "$W/emu.out" 2> "$W/emu.err" &
EMU_PID=$!
for _ in $(seq 50); do [ -s "$W/emu.out" ] && break; sleep 0.1; done
PTY=$(head -1 "$W/emu.out")
[ -n "$PTY" ] || fail "the emulator printed no device"
timeout 300 "$BG" run --robot "serial:$PTY" --calibration "$W/cal.json" --object hexnut --out "$W/serial" > "$W/serial.log" 2>&1
rc=$?
kill $EMU_PID 2>/dev/null; wait $EMU_PID 2>/dev/null
[ $rc -eq 0 ] || fail "serial run exited $rc: $(tail -5 "$W/serial.log")"
[ "$(json "$W/serial/run.json" 'd["status"]')" = held ] || fail "serial run.json status"

# 3b. Over the serial line with the next-best views: the extra views and sweeps are flown by the
# driver, the capture holds them, and the pick still holds.
"$EMU" --object hexnut --pose flat --seed 1 > "$W/emu3.out" 2> "$W/emu3.err" &
EMU_PID=$!
for _ in $(seq 50); do [ -s "$W/emu3.out" ] && break; sleep 0.1; done
PTY=$(head -1 "$W/emu3.out")
timeout 400 "$BG" run --robot "serial:$PTY" --calibration "$W/cal.json" --object hexnut --views auto --out "$W/serial-auto" > "$W/serial-auto.log" 2>&1
rc=$?
kill $EMU_PID 2>/dev/null; wait $EMU_PID 2>/dev/null
[ $rc -eq 0 ] || fail "serial auto run exited $rc: $(tail -5 "$W/serial-auto.log")"
[ "$(json "$W/serial-auto/run.json" 'd["status"]')" = held ] || fail "serial auto run.json status"
grep -q "^\[.*\] extra .*sweep" "$W/serial-auto.log" || fail "serial auto run flew no extra sweep: $(grep extra "$W/serial-auto.log")"
[ "$(json "$W/serial-auto/run.json" '[s["name"] for s in d["stages"]].count("plan (with extra views)")')" = 1 ] \
  || fail "serial auto run.json has no re-plan stage"
# The frames grabbed depend on the host's load (the serial sweep grabs in real time), so the
# capture is checked against what the log says each sweep grabbed: the plan's sweep and the extra
# sweeps' frames, all of them in the capture, and the extras more than none.
PLAN_FRAMES=$(sed -n 's/.*\] laser sweep: \([0-9]*\) frames.*/\1/p' "$W/serial-auto.log" | head -1)
EXTRA_FRAMES=$(sed -n 's/.*\] extra .*sweep.*: \([0-9]*\) frames$/\1/p' "$W/serial-auto.log" | awk '{s += $1} END {if (NR) print s}')
[ -n "$PLAN_FRAMES" ] && [ -n "$EXTRA_FRAMES" ] && [ "$EXTRA_FRAMES" -gt 0 ] \
  || fail "serial auto run logged no frames for its sweeps: $(grep -E 'laser sweep|extra' "$W/serial-auto.log")"
[ "$(json "$W/serial-auto/capture/capture.json" "len(d['laser']['frames']) == $PLAN_FRAMES + $EXTRA_FRAMES")" = True ] \
  || fail "serial auto capture does not hold the plan's $PLAN_FRAMES and the extra sweeps' $EXTRA_FRAMES frames"

# 4. The controller vanishes mid-run: the run stops with a connection or timeout error naming the
# command, exit 5, and keeps the capture so far and the log.
"$EMU" --object hexnut --pose flat --seed 1 > "$W/emu2.out" 2> /dev/null &
EMU_PID=$!
for _ in $(seq 50); do [ -s "$W/emu2.out" ] && break; sleep 0.1; done
PTY=$(head -1 "$W/emu2.out")
timeout 120 "$BG" run --robot "serial:$PTY" --calibration "$W/cal.json" --object hexnut --out "$W/cut" > "$W/cut.log" 2>&1 &
RUN_PID=$!
for _ in $(seq 300); do grep -q "view 3/9" "$W/cut.log" 2>/dev/null && break; sleep 0.1; done
kill -9 $EMU_PID; wait $EMU_PID 2>/dev/null
wait $RUN_PID
rc=$?
[ $rc -eq 5 ] || fail "a lost controller: exit $rc, expected 5: $(tail -5 "$W/cut.log")"
grep -Eq "error: (connection|timeout|protocol) error in '" "$W/cut.log" || fail "the error names no command: $(tail -3 "$W/cut.log")"
# Nothing is left to confirm the stop: run.json and the message must say so, not "stopped".
[ "$(json "$W/cut/run.json" 'd["status"]')" = "stop not confirmed" ] || fail "cut run.json status"
[ "$(json "$W/cut/run.json" 'd["stop"]')" = "NOT confirmed: power the arm down" ] || fail "cut run.json stop"
grep -q "^stop NOT confirmed: power the arm down" "$W/cut.log" || fail "the exit message hides the unconfirmed stop"
[ -e "$W/cut/capture/capture.json" ] || fail "the capture so far was not kept"

# 4b. The controller answers a motion with bytes that are not text (a terminal escape, 0xff): a
# protocol error (exit 5) naming the command, the stop confirmed (the controller still answers
# ABORT), run.json written, and no raw byte echoed.
"$EMU" --object hexnut --pose flat --seed 1 --fault binary --fault-verb MOVE > "$W/emu3.out" 2> /dev/null &
EMU_PID=$!
for _ in $(seq 50); do [ -s "$W/emu3.out" ] && break; sleep 0.1; done
PTY=$(head -1 "$W/emu3.out")
timeout 120 "$BG" run --robot "serial:$PTY" --calibration "$W/cal.json" --object hexnut --out "$W/binary" > "$W/binary.log" 2>&1
rc=$?
kill $EMU_PID 2>/dev/null; wait $EMU_PID 2>/dev/null
[ $rc -eq 5 ] || fail "a binary reply: exit $rc, expected 5: $(tail -5 "$W/binary.log")"
grep -q "protocol error in 'MOVE" "$W/binary.log" || fail "a binary reply: no protocol error naming MOVE: $(tail -3 "$W/binary.log")"
! LC_ALL=C grep -q $'[\x01-\x08\x0b-\x1f\x7f-\xff]' "$W/binary.log" || fail "raw controller bytes reached the terminal"
[ "$(json "$W/binary/run.json" 'd["stop"]')" = confirmed ] || fail "a binary reply: the stop was not confirmed"
grep -q "^stop confirmed" "$W/binary.log" || fail "a binary reply: no 'stop confirmed' line"

# 5. Bad usage and bad input.
"$BG" run --robot bogus > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "--robot bogus: exit $rc, expected 2"
"$BG" run --robot serial:/dev/null > "$W/nocal.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q -- "--calibration" "$W/nocal.log" || fail "serial without a calibration: exit $rc"
"$BG" run --robot sim --calibration "$W/missing.json" > "$W/missing.log" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "missing.json" "$W/missing.log" || fail "a missing calibration file: exit $rc"
echo '{"format": "calibration/1"}' > "$W/bad.json"
"$BG" run --robot sim --calibration "$W/bad.json" > "$W/bad.log" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "bad.json: camera" "$W/bad.log" || fail "a calibration without camera: exit $rc $(cat "$W/bad.log")"
"$BG" run --robot serial:/dev/does-not-exist --calibration "$W/cal.json" > "$W/nodev.log" 2>&1; rc=$?
[ $rc -eq 5 ] && grep -q "does-not-exist" "$W/nodev.log" || fail "a missing serial device: exit $rc"
# Calibration over the serial line: the board rendered at the poses the controller reports, the
# calibration within 0.05 mm and 0.05 degree of the simulated rig's (the reports' precision).
"$EMU" --object hexnut --pose flat --seed 1 > "$W/emu4.out" 2> /dev/null &
EMU_PID=$!
for _ in $(seq 50); do [ -s "$W/emu4.out" ] && break; sleep 0.1; done
"$BG" calibrate --robot "serial:$(head -1 "$W/emu4.out")" --seed 1 --out "$W/cal-serial.json" > "$W/cal-serial.log" 2>&1
rc=$?
kill $EMU_PID 2>/dev/null; wait $EMU_PID 2>/dev/null
[ $rc -eq 0 ] || fail "calibrate over the serial line: exit $rc: $(tail -3 "$W/cal-serial.log")"
python3 - "$W/cal.json" "$W/cal-serial.json" <<'PYEOF' || fail "the serial calibration is off the simulated rig's"
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
fa, fb = a["flange_from_camera"], b["flange_from_camera"]
dt = math.dist([fa[3], fa[7], fa[11]], [fb[3], fb[7], fb[11]])
dr = max(abs(x - y) for x, y in zip(fa, fb) if abs(x) <= 1.0)  # the rotation's entries
sys.exit(0 if dt < 0.05 and dr < 1e-3 else 1)
PYEOF

echo "run CLI: all checks passed"
