#!/usr/bin/env bash
# Renders the user guide's pictures (docs/images/*.png) on the offscreen platform: the demo set
# is generated, annotated and reviewed by the real window, driven by keys (tools/doc_screenshots.cpp).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh markerlabel-cli doc_screenshots tst_sweepchart
cli=build/app/cli/markerlabel-cli
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" demo "$out/frames" --seed 1 >/dev/null
# Plain OpenCV passes: the demo set then has frames in the review queue for the pictures to show.
"$cli" annotate "$out/frames" --project "$out/demo.mlproj" --preset rcll --passes default >/dev/null 2>&1 || true
export QT_QPA_PLATFORM=offscreen
# ../shared/rosbags (beside the clone), when there, gives the bag import's topic dialog.
build/tools/doc_screenshots "$out/demo.mlproj" docs/images "$(test -d ../shared/rosbags && realpath ../shared/rosbags)"
MARKERLABEL_SCREENSHOT_SWEEP=docs/images/sweep.png build/tests/tst_sweepchart >/dev/null
echo "wrote docs/images/sweep.png"
