#!/usr/bin/env bash
# Builds in Release and runs the benchmark suite; JSON goes to bench.json (or the path given).
# Then the carving peers (bench/peers/: a NumPy voxel-centre carve and Open3D's carve_silhouette) on
# the same capture, and each one's time against ours from the same run.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench.json}"
bash scripts/build.sh
./build/bench/beamgrasp_bench --benchmark_out="$out" --benchmark_out_format=json

# Whole commands, as a user runs them: wall time and peak resident memory (the process's libraries
# included, which a benchmark inside one process cannot show), against issue 42's limits.
echo
echo "whole commands (wall time; peak RSS of the child, from getrusage)"
for args in "plan bracket-tilted 2 100" "plan bracket-tilted 0.5 250" "model hexnut-tilted 0.25 400" "model bracket-tilted 0.25 400"; do
  # shellcheck disable=SC2086
  /usr/bin/python3 - $args <<'PY'
import resource, subprocess, sys, tempfile, time
command, capture, beam, limit_mb = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
with tempfile.TemporaryDirectory() as out:
    start = time.monotonic()
    subprocess.run(["./build/app/beamgrasp", command, "datasets/" + capture, "--beam-size", beam, "--out", out + "/o"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - start
mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
print(f"  {command} {capture:15s} --beam-size {beam:5s} {wall:6.2f} s  {mb:6.1f} MB  (limit {limit_mb:.0f} MB: {'ok' if mb <= limit_mb else 'OVER'})")
PY
done

# The peers need Debian's python3-numpy and python3-open3d, for the system interpreter.
py=/usr/bin/python3
if ! "$py" -c 'import numpy, open3d' 2>/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-numpy python3-open3d >/dev/null
  else
    echo "peers skipped: python3-numpy and python3-open3d are not installed (sudo apt-get install them)"
    exit 0
  fi
fi
capture=datasets/bracket-tilted
numpy_json=$("$py" bench/peers/numpy_carve.py "$capture" 2.0 20)
open3d_json=$("$py" bench/peers/open3d_carve.py "$capture" 2.0 5)
"$py" - "$out" "$numpy_json" "$open3d_json" <<'EOF'
import json, sys
bench = json.load(open(sys.argv[1]))
ours = {b["name"]: b["real_time"] for b in bench["benchmarks"] if b["name"].startswith("BM_Carve/")}
peers = [json.loads(sys.argv[2]), json.loads(sys.argv[3])]
print("\ncarve, bracket-tilted, 2 mm, 9 views (ms; ratio = peer / ours)")
# "active": the variant the run-time dispatch picks on this CPU (AVX-512 is not assumed).
for name in ("BM_Carve/contour_active_2threads", "BM_Carve/contour_reference_1thread", "BM_Carve/active_2threads"):
    if name not in ours:
        continue
    line = f"  {name:40s} {ours[name]:8.3f}"
    for p in peers:
        line += f"   {p['peer']} {p['ms']:.2f} (x{p['ms'] / ours[name]:.1f})"
    print(line)
EOF
