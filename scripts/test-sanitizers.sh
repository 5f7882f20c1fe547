#!/usr/bin/env bash
# The whole test suite again in a clang build with AddressSanitizer and UndefinedBehaviorSanitizer
# (any report fails the test), then every libFuzzer target for FUZZ_SECONDS (default 30) each from
# its committed seeds. Run by scripts/test.sh; installs clang if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${ASAN_BUILD_DIR:-build-asan}
if [ ! -f "$build/build.ninja" ]; then
  # -O1 with line tables only: half the compile time of -O2 -g, stack traces still name lines.
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" \
    -DMARKERLABEL_SANITIZE=ON -DMARKERLABEL_FUZZ=ON -DMARKERLABEL_BUILD_BENCHMARKS=OFF -DMARKERLABEL_BUILD_TOOLS=OFF >/dev/null
fi
scripts/ninja-with-summary.sh "$build" cmake --build "$build" -j "$(nproc)"

export QT_QPA_PLATFORM=offscreen
# Leaks are checked in the fuzzers (our code alone); in the tests, GStreamer and libusb behind
# OpenCV's videoio leak on purpose at exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
echo "== $(date +%T) sanitizer tests"
# The tests labelled spawns-cli (tst_dataloss, tst_misusedinputs) start the CLI hundreds of
# times to attack its files; they ran in the plain build just before, and tst_cliapp runs the
# same commands here.
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 900 -LE spawns-cli

echo "== $(date +%T) fuzzing"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 scripts/fuzz.sh "$build" "${FUZZ_SECONDS:-30}"
