#!/usr/bin/env bash
# Renders the main window on the demo project (offscreen) to docs/screenshot-main.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
cli=build/app/cli/markerlabel-cli
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" demo "$out/frames" --seed 1 >/dev/null
"$cli" annotate "$out/frames" --project "$out/demo.mlproj" --preset rcll >/dev/null 2>&1 || true
QT_QPA_PLATFORM=offscreen build/app/markerlabel/markerlabel "$out/demo.mlproj" --screenshot docs/screenshot-main.png
echo "wrote docs/screenshot-main.png"
