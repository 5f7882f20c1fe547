#!/usr/bin/env bash
# The main job on bundled demo data: generate the demo set, annotate it, print the summary,
# and open the GUI on the project when a display is available.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh markerlabel-cli markerlabel # only the two programs: no test is built first
cli=build/app/cli/markerlabel-cli
out=demo-data
"$cli" demo "$out/frames" --seed 1
status=0
"$cli" annotate "$out/frames" --project "$out/demo.mlproj" --preset rcll --resume \
    --report "$out/report.json" || status=$?
"$cli" summary --project "$out/demo.mlproj"
echo "report: $out/report.json"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
  build/app/markerlabel/markerlabel "$out/demo.mlproj" &
fi
exit $status
