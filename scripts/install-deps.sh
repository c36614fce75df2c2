#!/usr/bin/env bash
# Installs the Debian 12 packages beamgrasp needs (as root; skips what is already there).
set -euo pipefail
packages=(cmake g++ make pkg-config libeigen3-dev libopencv-dev libembree-dev libxsimd-dev xtl-dev
          libtbb-dev libbenchmark-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
          libspdlog-dev libassimp-dev libboost-dev liborocos-kdl-dev liburdfdom-dev libmujoco-dev python3
          python3-dev pybind11-dev python3-numpy python3-pytest libaravis-dev libusb-1.0-0-dev aravis-tools-cli
          clang libclang-rt-14-dev)  # clang: the sanitizer subset and the fuzz targets (scripts/fuzz.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
