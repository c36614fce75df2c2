#!/bin/bash
# The second round of hostile input: one probe per defect that round found (crashes from finite
# numbers, hangs, lost or overwritten files, limits that a few kilobytes got around, messages that
# forged lines or named the wrong thing). Each runs through tests/app/probe.py, which checks the exit
# status, that the one-line message names the input and the reason, the time (10 s), the peak memory
# (300 MB) and that the folder around --out is unchanged.
# Usage: hostile_round2_test.sh BEAMGRASP SOURCE_DIR WORKDIR
set -u
BG=$(realpath "$1") SRC=$(realpath "$2") W=$3
# The small file systems some probes mount: never left mounted, by an earlier run or this one.
unmount_all() { awk -v w="$(realpath -m "$W")/" 'index($2, w) == 1 {print $2}' /proc/mounts | sort -r | xargs -r -n1 umount; }
unmount_all
trap unmount_all EXIT
rm -rf "$W" && mkdir -p "$W" && W=$(realpath "$W")
PROBE="python3 $SRC/tests/app/probe.py"
S=$SRC/datasets/hexnut-tilted
fail() { echo "FAIL: $*"; exit 1; }
# probe NAME RC REGEX [probe options] -- CMD...: the folder $W/box is watched (the commands write there).
probe() { local name=$1 rc=$2 re=$3; shift 3; $PROBE "$name" --rc "$rc" --match "$re" --watch "$W/box" "$@" || exit 1; }
mkdir -p "$W/box"
cd "$W/box" || exit 1
# mut PYTHON: a fresh copy of the tilted nut's capture as c/, its capture.json edited (the dict is j).
mut() {
  rm -rf c o && cp -r "$S" c
  python3 - c/capture.json "$1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[2])
open(sys.argv[1], "w").write(json.dumps(j))
PY
}
png() {  # png FILE W H CHANNELS ROWFUNC: a PNG from python, row i's bytes given by ROWFUNC(i)
  python3 - "$@" <<'PY'
import struct, sys, zlib
f, w, h, ch, rowf = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), eval("lambda i: " + sys.argv[5])
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
z = zlib.compressobj(6)
body = b"".join(z.compress(b"\0" + rowf(i)) for i in range(h)) + z.flush()
colour = {1: 0, 3: 2}[ch]
open(f, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour, 0, 0, 0)) +
                    chunk(b"IDAT", body) + chunk(b"IEND", b""))
PY
}
# The calibration the run probes read (the simulated rig's own).
"$BG" calibrate --robot sim --seed 1 --out "$W/cal.json" > /dev/null 2>&1 || fail "calibrate"

# --- Crashes from finite numbers ---------------------------------------------------------------
mut "j['camera']['K'][2] = 1e300"
probe C1-cx 1 "c/capture.json: camera.K: principal point \(1e\+300" -- "$BG" model c --out o
mut "j['camera']['K'][0] = 1e-300"
probe C1-fx 1 "camera.K: fx \(K\[0\]\) = 1e-300 px: focal lengths must lie between" -- "$BG" model c --out o
mut "j['camera']['K'][4] = 1e-300"
probe C1-fy 1 "camera.K: fy \(K\[4\]\)" -- "$BG" model c --out o
echo '{"jaw_width": 1e20}' > g.json
probe C2-jaw-width 1 "g.json: jaw_width: 1e\+20 mm is over the limit of 1000 mm" -- "$BG" plan "$S" --gripper g.json --out p
echo '{"finger_length": 1e300, "jaw_length": 1e300}' > g.json
probe C2-lengths 1 "g.json: (finger|jaw)_length: 1e\+300 mm is over the limit" -- "$BG" plan "$S" --gripper g.json --out p

echo '{"jaw_width": 1e-300}' > g.json
probe C2-tiny 1 "g.json: jaw_width: 1e-300 mm is under the least of 0.1 mm" -- "$BG" plan "$S" --gripper g.json --out p
mut "j['laser']['plane_in_camera'][3] = 1e300"
probe C1-plane-far 1 "laser.plane_in_camera: the light plane lies 1e\+300 mm from the camera, over the limit" -- "$BG" model c --out o

# --- Hangs ---------------------------------------------------------------------------------------
rm -rf c && cp -r "$S" c && rm c/capture.json && mkfifo c/capture.json
probe H1-capture 1 "c/capture.json: is a FIFO \(named pipe\), not a regular file" -- "$BG" model c --out o
mkfifo fifo.json
probe H1-gripper 1 "fifo.json: is a FIFO" -- "$BG" plan "$S" --gripper fifo.json --out p
probe H1-calibration 1 "fifo.json: is a FIFO" -- "$BG" run --robot sim --calibration fifo.json --object hexnut --no-physics --out r
rm -f fifo.json
rm -rf c && cp -r "$S" c
printf 'ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > c/truth/object.ply
probe H2 1 "c/truth/object.ply: PLY header declares 100000000 vertex elements, over the limit" -- "$BG" model c --eval --out o
# H3: the documented finest beam is a valid request and succeeds (its speed is the speed targets').
probe H3 0 "" --secs 120 --mb 2000 --out o -- "$BG" model "$S" --beam-size 0.25 --out o
python3 -c "import json; d=json.load(open('o/model.json')); assert d['beam_size'] == 0.25 and d['evidence']['volume_mm3'] > 0" ||
  fail "H3: the 0.25 mm model.json"
rm -rf o

# --- Exit 4 for the user's mistake, or a lost result ---------------------------------------------
long=$(printf 'a%.0s' $(seq 250))
probe X1-long-name 0 "" --out "$long" -- "$BG" model "$S" --out "$long"
[ -f "$long/model.json" ] || fail "X1: the 250-character --out was not written"
rm -rf "$long"
probe X1-proc 1 "^error: /proc/x: cannot" -- "$BG" model "$S" --out /proc/x
probe X1-dev-null 1 "^error: /dev/null/x: cannot be made: /dev/null is not a folder" -- "$BG" model "$S" --out /dev/null/x
mkdir -p ro
if mount -t tmpfs -o ro,size=64k tmpfs ro 2> /dev/null; then
  probe X1-read-only 1 "ro/x: cannot be written: .*ro: Read-only file system" -- "$BG" model "$S" --out ro/x
  umount ro
else
  echo "skip X1-read-only: cannot mount a read-only tmpfs here"
fi
rmdir ro
mut "j['workspace'] = {'min': [1e15] * 3, 'max': [1e15 + 120] * 3}"
probe X2 1 "c/capture.json: workspace: a corner lies 1e\+15 mm from the world origin, over the limit of 1e\+06 mm" -- "$BG" model c --out o
mut "j['views'][0]['camera_from_world'][3] = 1e12"
probe X2-pose 1 "views\[0\]\.camera_from_world: translation of 1e\+12 mm from the origin, over the limit" -- "$BG" model c --out o
# X3 (two writers into one --out) is io_test's OutputFolder.ALaterWriter...: it needs the rename delayed.

# --- Memory past the limits from tiny inputs ------------------------------------------------------
rm -rf c && cp -r "$S" c
python3 - c/views/00.png <<'PY'
# A deflate TIFF that decodes to 30000 x 30000 in a few kB: every strip points at one compressed block.
import struct, sys, zlib
w = h = 30000; rows = 100
block = zlib.compress(b"\0" * (w * rows), 9)
n = h // rows
ifd_at = 8 + len(block)
entries = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, 1, 8), (259, 3, 1, 8), (262, 3, 1, 1), (277, 3, 1, 1),
           (278, 4, 1, rows)]
offsets_at = ifd_at + 2 + 12 * 9 + 4
counts_at = offsets_at + 4 * n
entries += [(273, 4, n, offsets_at), (279, 4, n, counts_at)]
entries.sort()
ifd = struct.pack("<H", len(entries)) + b"".join(struct.pack("<HHII", *e) for e in entries) + struct.pack("<I", 0)
data = b"II*\0" + struct.pack("<I", ifd_at) + block + ifd + struct.pack("<%dI" % n, *([8] * n)) + \
       struct.pack("<%dI" % n, *([len(block)] * n))
open(sys.argv[1], "wb").write(data)
PY
[ "$(stat -c %s c/views/00.png)" -lt 100000 ] || fail "R1: the TIFF bomb is not small"
probe R1-tiff 1 "c/views/00.png: image header declares 30000x30000, over the limit" -- "$BG" model c --out o
rm -rf c && cp -r "$S" c
python3 - c/views/01.png <<'PY'
# A JPEG whose frame header sits after two 64 KiB comment segments, declaring 30000 x 30000.
import struct, sys
com = b"\xff\xfe" + struct.pack(">H", 65535) + b"x" * 65533
sof = b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, 30000, 30000, 1) + b"\x01\x11\x00"
open(sys.argv[1], "wb").write(b"\xff\xd8" + com + com + sof + b"\xff\xd9")
PY
probe R1-jpeg 1 "c/views/01.png: image header declares 30000x30000, over the limit" -- "$BG" model c --out o
rm -rf c && cp -r "$S" c && printf 'GIF89a\x01\x00\x01\x00\x00\x00\x00;' > c/views/02.png
probe R1-other-format 1 "c/views/02.png: not an image whose size can be read before decoding" -- "$BG" model c --out o
mut "fr = j['laser']['frames']; j['laser']['frames'] = [dict(fr[i % len(fr)], image='laser/000.png') for i in range(40)]"
png c/laser/000.png 640 480 3 'bytes([255, 0, 0] * 640) if i % 2 == 0 else bytes(1920)'
probe R2 1 "c/capture.json: laser.frames\[[0-9]+\] \(laser/000.png\): 153600 lit stripe peaks, over the limit of 5120" -- "$BG" model c --out o
mut "j['camera']['width'] = j['camera']['height'] = 4000; j.pop('overview', None); j['views'] = [dict(j['views'][0]) for _ in range(16)]"
png c/views/00.png 4000 4000 3 'bytes(12000)'
probe R3 1 "c/capture.json: views: the views, masks and overview decode to 256 Mpx, over the limit of 128 Mpx" -- "$BG" model c --out o
ranges=$(python3 -c "print(','.join(['1-100000'] * 20))")
probe R4-seeds 1 "^error: --seeds: over the limit of 100000 seeds" -- "$BG" eval --seeds "$ranges" --out e
probe R4-grid 1 "600000 runs, over the limit of 100000" -- "$BG" eval --objects hexnut,bracket --seeds 1-100000 --out e

# --- Files deleted or overwritten -------------------------------------------------------------------
mkdir -p s/res.old-999999 s/.res.tmp-999999-AbCdEf && echo data > s/res.old-999999/notes.txt && echo x > s/res.tmp-888888
echo mine > s/.res.tmp-999999-AbCdEf/notes.txt
mkdir -p s/.res.tmp-999998-GhIjKl && touch s/.res.tmp-999998-GhIjKl/.beamgrasp-temporary  # a killed run's, ours
"$BG" model "$S" --out s/res > /dev/null 2>&1 || fail "W1: model into s/res"
[ "$(cat s/res.old-999999/notes.txt)" = data ] && [ "$(cat s/res.tmp-888888)" = x ] ||
  fail "W1: the stale-temporary cleanup removed a user's sibling: $(ls -A s)"
[ "$(cat s/.res.tmp-999999-AbCdEf/notes.txt)" = mine ] || fail "W1: a hidden folder without our marker was removed"
[ ! -e s/.res.tmp-999998-GhIjKl ] || fail "W1: a killed run's marked temporary was not cleaned up"
rm -rf s
echo precious > victim
# Links planted at every name the old code would have used for the temporary (cal.json.tmp-PID).
for pid in $(seq $$ $(( $$ + 300 ))); do ln -sf "$W/box/victim" "cal.json.tmp-$pid"; ln -sf "$W/box/victim" ".cal.json.tmp-$pid"; done
"$BG" calibrate --robot sim --seed 1 --out cal.json > /dev/null 2>&1 || fail "W2: calibrate"
[ "$(cat victim)" = precious ] || fail "W2: a planted link's target was overwritten"
[ -f cal.json ] && [ ! -L cal.json ] || fail "W2: cal.json is not a regular file"
ln -s victim linked.json
probe W2-link-target 1 "linked.json: is a symbolic link: refusing to replace it" -- "$BG" calibrate --robot sim --out linked.json
mkfifo fifo-out.json
probe W2-fifo-target 1 "fifo-out.json: exists and is not a regular file" -- "$BG" calibrate --robot sim --out fifo-out.json
rm -f cal.json.tmp-* .cal.json.tmp-* cal.json victim linked.json fifo-out.json
"$BG" run --robot sim --calibration "$W/cal.json" --object hexnut --seed 1 --no-physics --out R > /dev/null 2>&1 ||
  fail "W3: the run"
probe W3-plan 1 "R: holds this command's input R/capture: refusing to replace it" -- "$BG" plan R/capture --out R
cp "$W/cal.json" R/calibration-in.json
probe W3-run 1 "R: holds this command's input R/calibration-in.json" -- "$BG" run --robot sim --calibration R/calibration-in.json --object hexnut --no-physics --out R
probe W3-model 1 "holds this command's input" -- "$BG" model R/capture --out .
rm -rf R
probe P1 2 "^error: --debug: 'o' overlaps --out 'o'" -- "$BG" model "$S" --out o --debug o
probe P1-inside 2 "^error: --debug: 'o/pictures' overlaps --out 'o'" -- "$BG" model "$S" --out o --debug o/pictures

# --- Messages -------------------------------------------------------------------------------------
mut "j['notes'] = 'x' * 50_000_000"
# A raw control character inside the 50 MB string: the parser stops there and quotes the token.
python3 -c "import sys; p=sys.argv[1]; s=open(p).read().replace('\"notes\": \"x', '\"notes\": \"\x01x', 1); open(p,'w').write(s)" c/capture.json
probe U1 1 "c/capture.json: not valid JSON: .*control character" -- "$BG" model c --out o
stderr_bytes=$("$BG" model c --out o 2>&1 >/dev/null | wc -c)
[ "$stderr_bytes" -lt 2000 ] || fail "U1: $stderr_bytes bytes of stderr for a 50 MB string"
mut "j['views'][0]['image'] = 'views/nosuch\u0000x'"
probe U2 1 "c/capture.json: views\[0\]\.image: path contains a NUL character" -- "$BG" model c --out o
mut "j['views'][0]['image'] = 'views/' + 'a' * 300"
probe U3 1 "views\[0\]\.image: a name in path .* is 300 bytes, longer than the file system allows" -- "$BG" model c --out o
mut "j['views'][0]['image'] = '../\x1b[31mX\x1b[0m\nerror: fake'"
probe U4 1 "views\[0\]\.image: path '\.\./\\\\x1b\[31mX\\\\x1b\[0m\\\\nerror: fake' leaves the capture folder" -- "$BG" model c --out o
rm -rf c && cp -r "$S" c
python3 -c "import sys; d=open(sys.argv[1],'rb').read(); open(sys.argv[2],'wb').write(d[:len(d)//2])" \
  "$SRC/tests/app/fixtures/view-640x480.jpg" c/views/00.png
probe U5 1 "c/views/00.png: image data is damaged or cut short \(views\[0\]\.image\): .*Premature end" -- "$BG" model c --out o
cp "$SRC/tests/app/fixtures/view-640x480.jpg" c/views/00.png
probe U5-whole-jpeg 0 "" --out o -- "$BG" model c --out o
rm -rf c && cp -r "$S" c && rm c/truth/object.ply && mkfifo c/truth/object.ply
probe U6 1 "c/truth/object.ply: is a FIFO \(named pipe\), not a regular file: refusing to read it as a mesh file \(truth.mesh\)" -- "$BG" model c --eval --out o
python3 - "$W/cal.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); j["laser"]["plane_in_camera"] = [1, 0, 0, 0]; json.dump(j, open("cal-plane.json", "w"))
j = json.load(open(sys.argv[1])); j["camera"]["K"][2] = 1e300; json.dump(j, open("cal-cx.json", "w"))
PY
probe U7-plane 1 "cal-plane.json: laser.plane_in_camera: the light plane passes within 1 mm of the camera centre" --secs 3 -- \
  "$BG" run --robot sim --calibration cal-plane.json --object hexnut --no-physics --out r
probe U7-cx 1 "cal-cx.json: camera.K: principal point" --secs 3 -- \
  "$BG" run --robot sim --calibration cal-cx.json --object hexnut --no-physics --out r
probe U7-eval 1 "cal-plane.json: laser.plane_in_camera" --secs 3 -- "$BG" eval --calibration cal-plane.json --seeds 1 --out e
rm -f cal-plane.json cal-cx.json
# A Middlebury folder made from the tilted nut's views (t in metres; the import scales by 1000).
mkdir -p mb && python3 - "$S/capture.json" mb <<'PY'
import json, shutil, sys
j = json.load(open(sys.argv[1])); K = j["camera"]["K"]; out = sys.argv[2]
lines = []
for i, v in enumerate(j["views"]):
    p = v["camera_from_world"]; R = [p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]]
    t = [p[3] / 1000, p[7] / 1000, p[11] / 1000]
    name = "v%02d.png" % i
    shutil.copy(sys.argv[1].replace("capture.json", v["image"]), out + "/" + name)
    lines.append(" ".join([name] + ["%.9g" % x for x in K + R + t]))
open(out + "/nut_par.txt", "w").write("%d\n%s\n" % (len(lines), "\n".join(lines)))
open(out + "/nut_good_silhouette_images.txt", "w").write("v00.png\nv01.png\nnosuch.png\n")
PY
probe U8 1 "mb/nut_good_silhouette_images.txt: names view 'nosuch.png', which the source does not have" -- "$BG" import middlebury mb --out imp
rm mb/nut_good_silhouette_images.txt
"$BG" import middlebury mb --box -60 -60 0 60 60 120 --out imp > /dev/null 2>&1 || fail "A1: the Middlebury folder made from the nut does not import"
rm -rf imp
cp mb/nut_par.txt mb/par.orig
# mb_line N PYTHON: edits the numbers of par line N (1-based over the views; x is the list of 21)
mb_line() {
  python3 - mb/par.orig mb/nut_par.txt "$1" "$2" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n"); k = int(sys.argv[3])
w = lines[k].split(); x = [float(v) for v in w[1:]]
exec(sys.argv[4])
lines[k] = " ".join([w[0]] + ["%.9g" % v for v in x]); open(sys.argv[2], "w").write("\n".join(lines))
PY
}
mb_line 2 "x[0:9] = [0] * 9"
probe A1-K-zero 1 "mb/nut_par.txt line 3: fx \(K\[0\]\) = 0 px: focal lengths must lie between 1 and 1e\+06 px" -- "$BG" import middlebury mb --out imp
mb_line 1 "x[0] = -x[0]"
probe A1-fx-negative 1 "mb/nut_par.txt line 2: fx \(K\[0\]\) = -1150 px" -- "$BG" import middlebury mb --out imp
mb_line 3 "x[9:18] = [0] * 9"
probe A1-R-zero 1 "mb/nut_par.txt line 4: R is not a rotation" -- "$BG" import middlebury mb --out imp
python3 -c "import sys; l=open('mb/par.orig').read().split('\n'); l[0]='3'; open('mb/nut_par.txt','w').write('\n'.join(l))"
probe A1-count 1 "mb/nut_par.txt line 5: a view beyond the 3 that the first line counts" -- "$BG" import middlebury mb --out imp
rm -rf mb
if mkdir -p full && mount -t tmpfs -o size=40k tmpfs full 2> /dev/null; then
  probe U9-disk-full 1 "full/o/model.ply: cannot write: No space left on device" -- "$BG" model "$S" --out full/o
  [ -z "$(ls -A full)" ] || fail "U9: a full disk left $(ls -A full)"
  umount full
else
  echo "skip U9-disk-full: cannot mount a small tmpfs here"
fi
rmdir full
# The same path through a file-size limit (any machine): the file named, the reason said.
(ulimit -f 16; exec $PROBE U9-file-size --rc 1 --match "^error: $W/box/fz/model.ply: cannot write: File too large" \
  --ignore-sigxfsz --watch "$W/box" -- "$BG" model "$S" --out fz) || exit 1

# --- Bad input accepted -----------------------------------------------------------------------------
ply() { printf 'ply\nformat ascii 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\nelement face %s\nproperty list uchar int vertex_indices\nend_header\n%b' "$@"; }
ply 3 1 '5 5 5\n5 5 5\n5 5 5\n3 0 1 2\n' > point.ply
probe A2-one-point 1 "point.ply: the object is 0 mm across: under 1 mm" -- "$BG" capture --sim --object point.ply --out cap
ply 4 4 '0 0 0\n1e-6 0 0\n0 1e-6 0\n0 0 1e-6\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > tiny.ply
probe A2-tiny 1 "tiny.ply: the object is 1e-06 mm across: under 1 mm" -- "$BG" capture --sim --object tiny.ply --out cap
ply 3 1 '0 0 0\n20 0 0\n0 20 0\n3 0 1 2\n' > open.ply
probe A2-open-triangle 1 "open.ply: the mesh encloses 0 mm\^3 .*not a closed solid" -- "$BG" capture --sim --object open.ply --out cap
ply 4 2 '0 0 0\n20 0 0\n20 20 0\n0 20 0\n3 0 1 2\n3 0 2 3\n' > flat.ply
probe A2-flat 1 "flat.ply: the mesh encloses 0 mm\^3 .*not a closed solid" -- "$BG" capture --sim --object flat.ply --out cap
ply 4 4 '0 0 0\n1e6 0 0\n0 1e6 0\n0 0 1e6\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > km.ply
probe A2-km 1 "km.ply: the object is 1e\+06 mm across: over 1000 mm" -- "$BG" capture --sim --object km.ply --out cap
ply 1000000 1 '0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > claims.ply
probe A2-claims 1 "claims.ply: PLY header declares more elements than the file's" -- "$BG" capture --sim --object claims.ply --out cap
# What fuzz_image_mesh found: a PLY header that never ends, on which Assimp's reader loops forever.
tail -c +2 "$SRC/fuzz/corpus/image_mesh/ply-without-end-header" > endless.ply
probe A2-endless-header 1 "endless.ply: PLY header has no end_header line" -- "$BG" capture --sim --object endless.ply --out cap
rm -f ./*.ply
probe A3-seed 2 "^error: --seeds: seed 4294967297 is out of range \(0 to 4294967295\)" -- "$BG" eval --seeds 4294967297 --out e
mut "j['views'][0]['image'] = 'views/00.png\u0000junk'"
probe A3-nul 1 "views\[0\]\.image: path contains a NUL character" -- "$BG" model c --out o
probe E1 2 "^error: --view: 99 is out of range: the capture has 9 views \(0 to 8\)" -- "$BG" loo "$S" --view 99
rm -rf c
[ -z "$(ls -A "$W/box" | grep -v '^g.json$')" ] || fail "left behind in the probes' folder: $(ls -A "$W/box")"
echo "hostile round 2: all probes passed"
