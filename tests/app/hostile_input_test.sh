#!/bin/bash
# Hostile but fair input: every case ends in the documented exit status with a message
# naming the option, key or file at fault, never a crash, and never a half-replaced output.
# Usage: hostile_input_test.sh BEAMGRASP SOURCE_DIR WORKDIR [KILL_SEED]
set -u
BG=$(realpath "$1") SRC=$(realpath "$2") W=$3 SEED=${4:-15}
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*"; exit 1; }
CAP=$SRC/datasets/hexnut-flat
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
# expect RC PATTERN CMD...: runs CMD, checks the exit status and that stderr matches PATTERN.
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > "$W/out.log" 2> "$W/err.log"
  local rc=$?
  [ $rc -eq "$want" ] || fail "'$*': exit $rc, expected $want: $(head -c 600 "$W/err.log")"
  grep -Eq -- "$pattern" "$W/err.log" || fail "'$*': stderr does not match '$pattern': $(head -c 600 "$W/err.log")"
}
# A copy of the bundled capture to break.
fresh_capture() { rm -rf "$W/cap"; cp -r "$CAP" "$W/cap"; }
# edit_capture PYTHON: edits $W/cap/capture.json in place (the dict is d).
edit_capture() {
  python3 - "$W/cap/capture.json" "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[2])
open(sys.argv[1], "w").write(json.dumps(d))
PY
}

# 1. Every floating-point option of every subcommand refuses NaN and infinities (CLI11's Range lets
# NaN through; it crashed the renderer). The options are read from --help, so new ones are covered.
for sub in capture model plan run calibrate eval import loo bench; do
  "$BG" $sub --help > "$W/help.txt" 2>&1
  grep -Eo -- '--[a-z-]+ FLOAT( x [0-9]+)?' "$W/help.txt" | sort -u > "$W/floats.txt"
  while read -r opt _ times; do
    n=${times#x }; [ -n "$n" ] && [ "$n" -gt 0 ] 2>/dev/null || n=1
    for bad in nan inf -inf; do
      vals=(); for _ in $(seq "$n"); do vals+=("$bad"); done
      # An infinity may be caught by the option's own range first; NaN passes every range.
      expect 2 "^$opt: (value $bad is not a finite number|Value $bad not in range)" "$BG" $sub "$opt" "${vals[@]}"
      [ "$bad" = nan ] && { grep -q "value nan is not a finite number" "$W/err.log" || fail "$sub $opt nan: $(cat "$W/err.log")"; }
    done
  done < <(sed 's/ x / x/' "$W/floats.txt" | awk '{print $1, $2, $3}')
done
grep -q -- "--elevation" <("$BG" capture --help) || fail "the help lost --elevation"
expect 2 "^--pose-error-mm: value nan" "$BG" run --pose-error-mm nan --out "$W/never"
expect 2 "^--view-gain: bogus not in \{rim,volume\}" "$BG" capture --sim --object hexnut --view-gain bogus --out "$W/never"
expect 2 "^--view-gain: bogus not in \{rim,volume\}" "$BG" run --view-gain bogus --out "$W/never"
expect 2 "^--view-gain: bogus not in \{rim,volume\}" "$BG" eval --view-gain bogus --out "$W/never"
expect 2 "^--register-views: bogus not in \{off,on,auto\}" "$BG" run --register-views bogus --out "$W/never"
expect 2 "^--register-views: bogus not in \{off,on,auto\}" "$BG" eval --register-views bogus --out "$W/never"
expect 2 "^--surface: bogus not in \{ends,silhouettes,auto\}" "$BG" model "$CAP" --surface bogus --out "$W/never"
expect 2 "^--surface: bogus not in \{ends,silhouettes,auto\}" "$BG" plan "$CAP" --surface bogus --out "$W/never"
expect 2 "^--surface: bogus not in \{ends,silhouettes,auto\}" "$BG" eval --surface bogus --out "$W/never"
expect 2 "^--background: bogus not in \{auto,pad,colour\}" "$BG" model "$CAP" --background bogus --out "$W/never"
expect 2 "^--pad: bogus not in \{black,blue,green,grey,beige\}" "$BG" capture --sim --object hexnut --pad bogus --out "$W/never"
[ ! -e "$W/never" ] || fail "a refused run left its --out"

# 2. JSON numbers: infinities and out-of-range integers, named by key.
printf '{"max_opening": 1e999}' > "$W/gripper.json"
expect 1 "gripper.json: not valid JSON.*1e999" "$BG" plan "$CAP" --out "$W/p" --gripper "$W/gripper.json"
fresh_capture
edit_capture 'd["camera"]["width"] = 2**40'
expect 1 "camera.width.*out of range" "$BG" model "$W/cap" --out "$W/m"

# 3. Limits, refused before the memory or the time is spent.
fresh_capture
edit_capture 'd["workspace"] = {"min": [-5e5, -5e5, 0], "max": [5e5, 5e5, 1e6]}'
expect 1 "workspace / beam size.*over the limit of 1e\+06 beams" timeout 20 "$BG" model "$W/cap" --out "$W/m"
edit_capture 'd["workspace"] = {"min": [-5e11, -5e11, 0], "max": [5e11, 5e11, 1e12]}'
expect 1 "over the limit" timeout 20 "$BG" model "$W/cap" --out "$W/m"
fresh_capture
edit_capture 'd["views"] = d["views"] * 40'
expect 1 "views: 360 views, over the limit of 256" "$BG" model "$W/cap" --out "$W/m"
# A PNG header declaring 100000 x 100000, and a real 20000 x 20000 zlib bomb (a few kB on disk).
fresh_capture
python3 - "$W/cap/views/00.png" "$W/cap/views/01.png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
def png(w, h, idat): return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
                             chunk(b"IDAT", idat) + chunk(b"IEND", b""))
open(sys.argv[1], "wb").write(png(100000, 100000, b""))
z = zlib.compressobj(9)
row = b"\0" * 20001
open(sys.argv[2], "wb").write(png(20000, 20000, b"".join(z.compress(row) for _ in range(20000)) + z.flush()))
PY
expect 1 "views/00.png: image header declares 100000x100000, over the limit" "$BG" model "$W/cap" --out "$W/m"
cp "$CAP/views/00.png" "$W/cap/views/00.png"
expect 1 "views/01.png: image header declares 20000x20000, over the limit" timeout 20 "$BG" model "$W/cap" --out "$W/m"
# A corrupt PNG: our message first, with the decoder's complaint inside it, not libpng lines before.
fresh_capture
head -c 3000 "$CAP/views/02.png" > "$W/cap/views/02.png"
expect 1 "^error: .*views/02.png: cannot decode image \(views\[2\]\.image\)" "$BG" model "$W/cap" --out "$W/m"
[ "$(wc -l < "$W/err.log")" -eq 1 ] || fail "decoder lines around the error: $(cat "$W/err.log")"

# 4. Paths: a symlink out of the capture, a folder where an image should be.
fresh_capture
rm "$W/cap/views/01.png" && ln -s /etc/passwd "$W/cap/views/01.png"
expect 1 "views\[1\]\.image: path 'views/01.png' leads out of the capture folder through a symbolic link" \
  "$BG" model "$W/cap" --out "$W/m"
rm "$W/cap/views/01.png" && mkdir "$W/cap/views/01.png"
expect 1 "views/01.png: is a folder, not an image file" "$BG" model "$W/cap" --out "$W/m"
expect 1 "is a folder, not a JSON file" "$BG" plan "$CAP" --out "$W/p" --gripper "$W"
mkdir -p "$W/folder.ply"
expect 1 "is a folder, not a mesh file" "$BG" capture --sim --object "$W/folder.ply" --out "$W/c"
expect 1 "object '$W': not a known object .hexnut, bracket, cylinder" "$BG" capture --sim --object "$W" --out "$W/c"

# 5. Meshes: a face naming a vertex that does not exist.
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n10 0 0\n0 10 0\n3 0 1 7\n' > "$W/bad.ply"
expect 1 "bad.ply: .*out of range" "$BG" capture --sim --object "$W/bad.ply" --out "$W/c"
[ ! -e "$W/c" ] || fail "a refused capture left its --out"

# 6. The laser: a plane through the camera centre is bad input; frames without a line are reported.
fresh_capture
edit_capture 'd["laser"]["plane_in_camera"][3] = 0.0'
expect 1 "laser.plane_in_camera: the light plane passes within 1 mm of the camera centre" "$BG" model "$W/cap" --out "$W/m"
fresh_capture
python3 - "$W/cap/laser/010.png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
raw = b"".join(b"\0" + b"\0" * (640 * 3) for _ in range(480))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 640, 480, 8, 2, 0, 0, 0)) +
                              chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
PY
"$BG" model "$W/cap" --out "$W/m" > "$W/err.log" 2>&1 || fail "a dark laser frame failed the model: $(cat "$W/err.log")"
grep -q "1 of 58 laser frames show no laser line" "$W/err.log" || fail "no warning for a dark laser frame: $(cat "$W/err.log")"
[ "$(json "$W/m/model.json" 'any("show no laser line" in w for w in d["warnings"])')" = True ] || fail "model.json lacks the warning"

# 7. Usage: an unknown subcommand is named; an unknown kernel variant is an error, not a quiet
# fallback (like simdjson's unsupported implementation), and `--kernels` says so too.
expect 2 "unknown subcommand 'frobnicate'" "$BG" frobnicate
expect 1 "^error: BEAMGRASP_KERNELS: 'avx1024' is not a kernel variant this CPU supports \(supported: .*reference\)" \
  env BEAMGRASP_KERNELS=avx1024 "$BG" model "$CAP" --out "$W/never"
[ ! -e "$W/never" ] || fail "a refused kernel variant left its --out"
expect 1 "BEAMGRASP_KERNELS: 'avx1024'" env BEAMGRASP_KERNELS=avx1024 "$BG" --kernels
env BEAMGRASP_KERNELS=reference "$BG" --kernels | grep -q "^active: reference forced by BEAMGRASP_KERNELS" ||
  fail "BEAMGRASP_KERNELS=reference was not taken"

# 8. Output folders: refused before any work unless they are ours, replaced whole.
expect 1 "^error: --out: empty path" "$BG" model "$CAP" --out ""
touch "$W/a-file"
expect 1 "a-file: exists and is not a folder" "$BG" model "$CAP" --out "$W/a-file"
mkdir -p "$W/precious" && echo keep > "$W/precious/notes.txt"
start=$(date +%s)
expect 1 "precious: exists and is not an output folder of this command \(it holds no capture.json\)" \
  "$BG" capture --sim --object hexnut --out "$W/precious"
[ "$(cat "$W/precious/notes.txt")" = keep ] || fail "capture --out touched a folder that is not a capture"
expect 1 "precious: exists and is not an output folder" "$BG" model "$CAP" --out "$W/precious"
(cd "$W/precious" && expect 1 "exists and is not an output folder" "$BG" capture --sim --object hexnut --out .) || exit 1
expect 1 "precious: is a folder: an output file was expected here" "$BG" calibrate --robot sim --out "$W/precious"
expect 1 "precious: exists and is not an output folder of this command \(it holds no pictures.txt\)" \
  "$BG" model "$CAP" --out "$W/m2" --debug "$W/precious"
[ ! -e "$W/m2" ] || fail "a refused --debug left the model written"
[ "$(cat "$W/precious/notes.txt")" = keep ] || fail "model --debug touched a folder that is not its pictures"
[ $(( $(date +%s) - start )) -lt 15 ] || fail "the output checks came after the long work"
ls -a "$W" | grep -q "tmp-" && fail "temporaries left beside the outputs: $(ls -a "$W")"

# 9. Killed at random points (seeded), `model` into an existing folder leaves the old complete set
# or the new complete set, never a mix; into a fresh folder, nothing or the new complete set.
"$BG" model "$CAP" --out "$W/ref-old" --beam-size 4 > /dev/null 2>&1 || fail "reference model (4 mm)"
"$BG" model "$CAP" --out "$W/ref-new" > /dev/null 2>&1 || fail "reference model (2 mm)"
start_ns=$(date +%s%N); "$BG" model "$CAP" --out "$W/timing" > /dev/null 2>&1; end_ns=$(date +%s%N)
span_ms=$(( (end_ns - start_ns) / 1000000 + 50 ))
same_set() {  # same_set DIR REF: the same files, the meshes byte for byte
  [ "$(cd "$1" && ls -A | sort | tr '\n' ' ')" = "$(cd "$2" && ls -A | sort | tr '\n' ' ')" ] &&
    cmp -s "$1/model.ply" "$2/model.ply" && cmp -s "$1/surface_points.ply" "$2/surface_points.ply" &&
    [ "$(json "$1/model.json" 'd["beam_size"]')" = "$(json "$2/model.json" 'd["beam_size"]')" ]
}
RANDOM=$SEED
old=0 new=0
for i in $(seq 16); do
  rm -rf "$W/out" && cp -r "$W/ref-old" "$W/out"
  fresh=$(( i % 4 == 0 ))
  [ $fresh -eq 1 ] && rm -rf "$W/out"
  # Half the kills land in the last third of the run, where the files are written.
  if [ $(( i % 2 )) -eq 0 ]; then delay_ms=$(( RANDOM % span_ms )); else delay_ms=$(( span_ms * 2 / 3 + RANDOM % (span_ms / 3) )); fi
  "$BG" model "$CAP" --out "$W/out" > /dev/null 2>&1 &
  pid=$!
  sleep "$(awk -v ms="$delay_ms" 'BEGIN { printf "%.3f", ms / 1000 }')"
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  if [ -e "$W/out" ]; then
    if same_set "$W/out" "$W/ref-new"; then new=$((new + 1))
    elif [ $fresh -eq 0 ] && same_set "$W/out" "$W/ref-old"; then old=$((old + 1))
    else fail "kill $i after ${delay_ms} ms left a mixed or partial folder: $(ls -A "$W/out")"
    fi
  fi
done
# A later run into the same folder cleans up what the killed ones left.
"$BG" model "$CAP" --out "$W/out" > /dev/null 2>&1 || fail "a model after the kills failed"
same_set "$W/out" "$W/ref-new" || fail "the model after the kills differs"
ls -A "$W" | grep -q "^\.out\.tmp-" && fail "stale temporaries were not cleaned up: $(ls -A "$W")"
echo "kills: $old left the old set, $new the new set (span ${span_ms} ms)"
echo "hostile input: all checks passed"
