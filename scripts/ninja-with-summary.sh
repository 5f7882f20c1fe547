#!/usr/bin/env bash
# scripts/ninja-with-summary.sh BUILD_DIR COMMAND...: runs a build command and, when it fails,
# ends its output with a short summary: the failed steps and their error lines (without the
# compiler's command lines, which run to thousands of characters and push the cause out of a
# CI excerpt), and the free disk and memory, since a full disk or a killed linker look the same.
set -uo pipefail
build_dir=$1
shift
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$@" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
if [ "$status" -ne 0 ]; then
  echo "== build failed (exit $status): summary"
  # ninja's command lines start with ": && " or a compiler path; keep every other line, cut short.
  grep -v -E '^(: && |/usr/bin/|\[[0-9]+/[0-9]+\] )' "$log" | cut -c1-300 | tail -n 40
  echo "-- disk (build dir $build_dir):"
  df -h "$build_dir" 2>/dev/null || df -h .
  echo "-- memory:"
  free -m 2>/dev/null || true
  if command -v dmesg >/dev/null && dmesg 2>/dev/null | tail -n 200 | grep -qi "killed process"; then
    echo "-- the kernel killed a process (out of memory):"
    dmesg | grep -i "killed process" | tail -n 3
  fi
fi
exit "$status"
