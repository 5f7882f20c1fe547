#!/bin/sh
# The detector's test range: frames rendered afresh, run through the detector and reported as
# totals only. Nobody looks at these frames one by one, so no rule can be fitted to them; the
# README's detection figures come from here, with the validation groups beside them.
#   camera-like generator (markerlabel-cli demo --backgrounds), test seeds 2001-2012
#     (tuning seeds are 1-12, validation groups 101-103 ... 1201-1203);
#   the second generator (tools/second_camera_set.py: frames made another way, sharing no code
#     with the first), test seeds 2001-2004; it needs Debian's python3-opencv.
# Usage: scripts/detection-test-range.sh [BUILD_DIR]   (about 10 minutes on 2 cores)
set -eu
cd "$(dirname "$0")/.."
build=${1:-build}
cli=$build/app/cli/markerlabel-cli
evaluate=$build/tools/detection_eval
backgrounds=/usr/share/doc/opencv-doc/examples/data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
for seed in $(seq 2001 2012); do
    "$cli" demo "$work/camera$seed" --seed "$seed" --backgrounds "$backgrounds" >/dev/null 2>&1
done
echo "== camera-like generator, test seeds 2001-2012"
"$evaluate" --totals --passes default,robust "$work"/camera*
if /usr/bin/python3 -c 'import cv2' 2>/dev/null; then
    for seed in 2001 2002 2003 2004; do
        /usr/bin/python3 tools/second_camera_set.py "$work/second$seed" --seed "$seed" \
            --backgrounds "$backgrounds" >/dev/null
    done
    echo "== second generator, test seeds 2001-2004"
    "$evaluate" --totals --passes default,robust "$work"/second*
else
    echo "== second generator skipped: /usr/bin/python3 has no cv2 (apt-get install python3-opencv)"
fi
