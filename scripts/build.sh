#!/usr/bin/env bash
# Configures and builds MarkerLabel into build/ (Release with debug info).
# scripts/build.sh TARGET... builds only those targets (and what they need), e.g. the demo's two
# programs without the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
if [ $# -gt 0 ]; then
  cmake --build build -j "$(nproc)" --target "$@"
else
  cmake --build build -j "$(nproc)"
fi
