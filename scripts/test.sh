#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (GUI tests on the offscreen platform).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
export QT_QPA_PLATFORM=offscreen
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
scripts/check-package.sh
# The whole suite again with AddressSanitizer + UBSan (clang), then 60 s per fuzz target.
scripts/test-sanitizers.sh
