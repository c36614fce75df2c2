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

# COLMAP and NeRF: a bundled rendered capture written in each format (an independent writer here),
# imported with no option but the format, and modelled; the command says the scale, up and
# workspace it chose (tests/io/colmap_nerf_import_test.cpp checks the cameras themselves).
python3 - "$SRC/datasets/bracket-tilted" "$W/formats" <<'PY' || fail "writing the COLMAP and NeRF files"
import json, math, os, shutil, sys
src, out = sys.argv[1], sys.argv[2]
c = json.load(open(os.path.join(src, "capture.json")))
def quaternion(R):  # Shepperd: from the largest of w, x, y, z, so no division by a small one
    tr = R[0][0] + R[1][1] + R[2][2]
    if tr > 0:
        s = 2 * math.sqrt(1 + tr)
        return [s / 4, (R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s]
    i = max(range(3), key=lambda k: R[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * math.sqrt(1 + R[i][i] - R[j][j] - R[k][k])
    q = [0.0] * 4
    q[0] = (R[k][j] - R[j][k]) / s
    q[1 + i] = s / 4
    q[1 + j] = (R[j][i] + R[i][j]) / s
    q[1 + k] = (R[k][i] + R[i][k]) / s
    return q
os.makedirs(os.path.join(out, "images"))
cams, imgs, frames = [], [], []
for i, v in enumerate(c["views"]):
    k = v.get("camera", c["camera"])
    K, d = k["K"], k.get("dist", [0] * 5)
    name = "v%d.png" % i
    shutil.copy(os.path.join(src, v["image"]), os.path.join(out, "images", name))
    cams.append("%d OPENCV %d %d %r %r %r %r %r %r %r %r" % (i + 1, k["width"], k["height"], K[0], K[4], K[2] + 0.5, K[5] + 0.5, d[0], d[1], d[2], d[3]))
    m = v["camera_from_world"]
    R = [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]]
    t = [m[3], m[7], m[11]]
    q = quaternion(R)
    imgs.append("%d %r %r %r %r %r %r %r %d %s\n" % (i + 1, q[0], q[1], q[2], q[3], t[0], t[1], t[2], i + 1, name))
    # camera-to-world, then the OpenGL camera axes (y and z flipped)
    Rt = [[R[j][i2] for j in range(3)] for i2 in range(3)]
    o = [-sum(Rt[r][j] * t[j] for j in range(3)) for r in range(3)]
    tm = [[Rt[r][0], -Rt[r][1], -Rt[r][2], o[r]] for r in range(3)] + [[0, 0, 0, 1]]
    frames.append({"file_path": "images/v%d" % i, "transform_matrix": tm, "fl_x": K[0], "fl_y": K[4],
                   "cx": K[2] + 0.5, "cy": K[5] + 0.5, "k1": d[0], "k2": d[1], "p1": d[2], "p2": d[3]})
open(os.path.join(out, "cameras.txt"), "w").write("# written by import_loo_cli_test.sh\n" + "\n".join(cams) + "\n")
open(os.path.join(out, "images.txt"), "w").write("".join(imgs))
json.dump({"frames": frames}, open(os.path.join(out, "transforms.json"), "w"))
PY
for f in colmap nerf; do
  "$BG" import $f "$W/formats" --out "$W/$f" > "$W/$f.log" 2>&1 || fail "import $f: $(cat "$W/$f.log")"
  grep -q "scale .* (chosen: the workspace 120 mm), up .* (from the cameras), workspace .* (the object's silhouettes in 9 views)" \
    "$W/$f.log" || fail "import $f does not say what it chose: $(cat "$W/$f.log")"
  "$BG" model "$W/$f" --out "$W/$f-model" > "$W/$f-model.log" 2>&1 || fail "model of the $f import: $(tail -3 "$W/$f-model.log")"
done
"$BG" import colmap "$W/nowhere" --out "$W/x" > "$W/bad-colmap.log" 2>&1
rc=$?; [ $rc -eq 1 ] && grep -q "nowhere" "$W/bad-colmap.log" || fail "colmap: a missing model (exit $rc)"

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
"$BG" loo "$W/dino" --view 4 --peer --json > "$W/loo-peer.json" 2> "$W/loo-peer.err" || fail "loo --peer: $(cat "$W/loo-peer.err")"
python3 - "$W/loo-peer.json" <<'PY' || fail "loo --peer json: $(cat "$W/loo-peer.json")"
import json, sys
j = json.load(open(sys.argv[1]))
p = j["views"][0]["peer"]
assert 0.5 < p["iou"] <= 1 and 0 <= p["missed"] <= 1, p
assert j["peer_median_iou"] == p["iou"] and j["peer_min_iou"] == p["iou"], j
PY
"$BG" loo "$W/dino" --view 4 --peer | grep -q "voxel-centre peer at 2.00 mm: median IoU" || fail "loo --peer prints no peer line"
"$BG" loo "$W/dino" --view 4 --debug "$W/loo-debug" > /dev/null 2> "$W/loo-debug.err" || fail "loo --debug: $(cat "$W/loo-debug.err")"
[ -s "$W/loo-debug/04.png" ] && [ -s "$W/loo-debug/pictures.txt" ] || fail "loo --debug pictures: $(ls "$W/loo-debug")"
# A --debug folder that is the capture is refused before any work, and the capture is left whole.
"$BG" loo "$W/dino" --view 4 --debug "$W/dino" > /dev/null 2> "$W/loo-debug-bad.err"
rc=$?; [ $rc -eq 1 ] || fail "loo --debug onto the capture should exit 1 (exit $rc)"
[ -s "$W/dino/capture.json" ] || fail "loo --debug onto the capture touched it"
"$BG" loo "$W/dino" --view 4 --min-median 0.999 > /dev/null 2>&1
rc=$?; [ $rc -eq 3 ] || fail "--min-median above the median should exit 3 (exit $rc)"
"$BG" model "$W/dino" --out "$W/model" --debug "$W/debug" > "$W/model.log" 2>&1 || fail "model --debug: $(cat "$W/model.log")"
[ "$(ls "$W/debug/views" | wc -l)" -eq 15 ] || fail "debug views: $(ls "$W/debug/views")"
[ -s "$W/debug/views/held_out_dinoSR0003.png" ] || fail "no held-out debug picture"
echo "PASS"
