#!/bin/bash
# The installable package: `cmake --install` into a prefix; a project outside the tree builds
# against find_package(beamgrasp) and plans a grasp on a bundled capture; the installed program,
# moved elsewhere with its prefix, runs the whole simulated cycle finding its data beside it; the
# installed Python module (when PYTHON names the interpreter) imports, plans and finds its data too.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR WORKDIR
set -u
BUILD=$(realpath "$1") SRC=$(realpath "$2") W=$3
rm -rf "$W" && mkdir -p "$W" && W=$(realpath "$W")
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$BUILD" --prefix "$W/prefix" > "$W/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$W/install.log")"
for f in bin/beamgrasp bin/beamgrasp-controller-emulator share/beamgrasp/crs_f3_like.urdf lib/beamgrasp/libbeamgrasp_opencv_io.so \
         include/beamgrasp/engine/model/model_pipeline.hpp lib/cmake/beamgrasp/beamgraspConfig.cmake; do
  [ -e "$W/prefix/$f" ] || fail "not installed: $f"
done
cmake -S "$SRC/examples/library" -B "$W/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$W/prefix" \
  > "$W/consumer-configure.log" 2>&1 || fail "find_package(beamgrasp): $(tail -20 "$W/consumer-configure.log")"
cmake --build "$W/consumer" -j2 > "$W/consumer-build.log" 2>&1 || fail "consumer build: $(tail -20 "$W/consumer-build.log")"
"$W/consumer/stream_and_plan" "$SRC/datasets/hexnut-flat" > "$W/consumer.out" 2>&1 || fail "consumer: $(cat "$W/consumer.out")"
python3 - "$W/consumer.out" <<'PY' || fail "consumer grasp: $(cat "$W/consumer.out")"
import re, sys
m = re.search(r"grasp width ([0-9.]+) mm", open(sys.argv[1]).read())
sys.exit(0 if m and abs(float(m.group(1)) - 30.0) < 2.5 else 1)
PY
# Moved: nothing of the build or source tree is named by the program any more.
mv "$W/prefix" "$W/moved"
cd "$W" && env -u BEAMGRASP_DATA_DIR "$W/moved/bin/beamgrasp" -v run --robot sim --object hexnut --out "$W/run" \
  > "$W/run.log" 2>&1 || fail "the moved program's run: $(tail -5 "$W/run.log")"
grep -q "arm URDF: $W/moved/share/beamgrasp/crs_f3_like.urdf" "$W/run.log" || fail "the moved program did not use its own data: $(grep -i urdf "$W/run.log")"
[ "$(python3 -c "import json; print(json.load(open('$W/run/run.json'))['status'])")" = held ] || fail "the moved program's pick"
# A view that is not PNG is decoded through OpenCV's plugin, the moved prefix's own.
cp -r "$SRC/datasets/hexnut-flat" "$W/jpeg-capture" && cp "$SRC/tests/app/fixtures/view-640x480.jpg" "$W/jpeg-capture/views/00.png"
"$W/moved/bin/beamgrasp" -v model "$W/jpeg-capture" --out "$W/jpeg-model" > "$W/jpeg.log" 2>&1 || fail "a JPEG view: $(tail -5 "$W/jpeg.log")"
grep -q "OpenCV plugin: $W/moved/lib/beamgrasp/libbeamgrasp_opencv_io.so" "$W/jpeg.log" || fail "the moved program did not load its own plugin: $(grep -i plugin "$W/jpeg.log")"
# The Python module, installed beside the libraries, imported from there and finding its data.
if [ -n "${PYTHON:-}" ]; then
  [ -n "$(ls "$W"/moved/lib/python3/dist-packages/beamgrasp*.so 2>/dev/null)" ] || fail "the Python module is not installed"
  (cd /tmp && env -u BEAMGRASP_DATA_DIR PYTHONPATH="$W/moved/lib/python3/dist-packages" "$PYTHON" -c "
import beamgrasp, os
c = beamgrasp.load_capture('$SRC/datasets/hexnut-flat')
g = beamgrasp.plan(beamgrasp.model(c))[0]
assert abs(g.width - 30) < 2.5, g.width
w = beamgrasp.sim.Workcell()          # the arm's URDF, found beside the module
assert beamgrasp.data_dir() == '$W/moved/share/beamgrasp', beamgrasp.data_dir()
print('python ok', g.width)") > "$W/python.log" 2>&1 || fail "the installed Python module: $(tail -5 "$W/python.log")"
fi
echo "package: all checks passed"
