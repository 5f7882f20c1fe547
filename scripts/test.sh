#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (GUI tests on the offscreen platform).
set -euo pipefail
cd "$(dirname "$0")/.."
phase() { echo "== $(date +%T) $*"; } # so a CI log shows where the time goes
phase build
df -h . | tail -n 1 # (free disk: a full disk fails a link with an unclear message)
scripts/build.sh
phase format check
scripts/check-format.sh
export QT_QPA_PLATFORM=offscreen
phase tests
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
phase package check
scripts/check-package.sh
# The whole suite again with AddressSanitizer + UBSan (clang), then 60 s per fuzz target.
phase sanitizers and fuzzing
scripts/test-sanitizers.sh
phase done
