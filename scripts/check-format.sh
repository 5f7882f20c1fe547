#!/usr/bin/env bash
# Fails when a C++ file differs from what clang-format (the repo's .clang-format, Debian 12's
# clang-format 14) makes of it; `scripts/check-format.sh --fix` rewrites them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
# third_party/ is vendored as it came.
mapfile -t files < <(git ls-files '*.cpp' '*.h' ':!third_party')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/clang-format.$$; then
  grep -E "^[^ ].*: (warning|error):" /tmp/clang-format.$$ | cut -d: -f1,2 | sort -u | head -20 >&2
  echo "clang-format: the files above are not formatted; run scripts/check-format.sh --fix" >&2
  rm -f /tmp/clang-format.$$
  exit 1
fi
rm -f /tmp/clang-format.$$
echo "clang-format: ${#files[@]} files formatted"
