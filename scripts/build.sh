#!/usr/bin/env bash
# Configures and builds MarkerLabel into build/ (Release with debug info).
# scripts/build.sh TARGET... builds only those targets (and what they need), e.g. the demo's two
# programs without the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
targets=()
if [ $# -gt 0 ]; then targets=(--target "$@"); fi
scripts/ninja-with-summary.sh build cmake --build build -j "$(nproc)" "${targets[@]}"
