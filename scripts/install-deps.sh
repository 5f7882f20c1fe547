#!/usr/bin/env bash
# Installs the Debian 12 packages MarkerLabel needs to build and test; does nothing when all are there.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6sql6-sqlite libgl-dev libqt6opengl6-dev
  libopencv-dev libopencv-contrib-dev
  xvfb xauth
  qt6-tools-dev qt6-l10n-tools
  clang libclang-rt-14-dev clang-format lld
  dpkg-dev file appstream desktop-file-utils groff-base
  strace libyaml-cpp-dev
  libzstd-dev liblz4-dev libbz2-dev zlib1g-dev libdeflate-dev libxxhash-dev
  opencv-doc
)
# libzstd/liblz4/libbz2/zlib: the ROS bag readers' chunk compressions and MCAP's CRC;
# libdeflate: the PNG frames written from raw bag images; libxxhash: content hashes of frames.
# lld: links the tests five times faster than ld.bfd.
# strace: the export kill test stops the CLI at chosen file-system steps.
# opencv-doc: its example photos are the camera-like frames' backgrounds (tst_markermodel, README).
# The tiny ONNX models in tests/data/onnx are committed; regenerating them needs python3-onnx
# (see tests/data/onnx/make_tiny_models.py), which the build and the tests do not.
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "run as root to install packages" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# The tests read MarkerLabel's files back with the ecosystem's own clients (tests/node: Foxglove's
# MCAP library and schemas, the Ajv JSON Schema validator), at the versions package-lock.json pins.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then echo "run as root to install packages" >&2; exit 1; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm
fi
clients="$(dirname "$0")/../tests/node"
if [ ! -d "$clients/node_modules" ] || [ "$clients/package-lock.json" -nt "$clients/node_modules" ]; then
  echo "installing the test clients in tests/node (npm ci)"
  npm ci --prefix "$clients" --no-audit --no-fund --loglevel=error
fi
