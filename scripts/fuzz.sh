#!/usr/bin/env bash
# Runs every libFuzzer target of a MARKERLABEL_FUZZ build for SECONDS each (two at a time),
# starting from the committed seeds in fuzz/corpus/<target>. New interesting inputs go to
# $FUZZ_WORK/<target> (a temporary folder unless set), crashes to $FUZZ_WORK/crashes.
# Longer runs: scripts/fuzz.sh build-asan 3600, then add good new inputs to fuzz/corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
seconds=${2:-60}
work=${FUZZ_WORK:-$(mktemp -d)}
mkdir -p "$work/crashes"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
targets=$(ls fuzz/corpus)
run() {
  local target=$1
  mkdir -p "$work/$target"
  if "$build/fuzz/$target" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$work/crashes/$target-" "$work/$target" "fuzz/corpus/$target" >"$work/$target.log" 2>&1; then
    echo "$target: $(grep -oE 'stat::number_of_executed_units: [0-9]+' "$work/$target.log" | grep -oE '[0-9]+$') runs, no failure"
  else
    echo "$target: FAILED" >&2
    tail -40 "$work/$target.log" >&2
    return 1
  fi
}
export -f run
export build seconds work
printf '%s\n' $targets | xargs -P 2 -I{} bash -c 'run {}'
