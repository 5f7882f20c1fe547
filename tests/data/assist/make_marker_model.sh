#!/usr/bin/env bash
# Renders the training frames, labels them with ArUco, exports them and trains the assist test
# model (see train_marker_model.py). Usage: make_marker_model.sh WORKDIR OUTDIR [EPOCHS]
set -euo pipefail
work=$1 out=$2 epochs=${3:-90}
here=$(cd "$(dirname "$0")" && pwd)
cli=${MARKERLABEL_CLI:-$here/../../../build/app/cli/markerlabel-cli}
backgrounds=/usr/share/doc/opencv-doc/examples/data # Debian's opencv-doc
mkdir -p "$work"
for seed in $(seq 11 22); do
  [ -f "$work/cam$seed/ground_truth.json" ] ||
    "$cli" demo "$work/cam$seed" --seed "$seed" --backgrounds "$backgrounds" > /dev/null
done
rm -rf "$work/train.mlproj" "$work/export"
"$cli" annotate "$work"/cam1? "$work"/cam2? --project "$work/train.mlproj" > /dev/null
# Only ArUco's own labels of frames it did not flag: what a first export holds.
"$cli" export --project "$work/train.mlproj" --out "$work/export" --include all \
  --split 0.9,0.1,0 --blur-synthesis 1 --seed 1
/usr/bin/python3 "$here/train_marker_model.py" "$work/export" "$out/marker_detector.onnx" \
  --epochs "$epochs"
