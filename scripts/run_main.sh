#!/usr/bin/env bash
# The main job of the README: set-up and build, then RGGCNN2 trained on the built-in synthetic
# Cornell-format data (generated on first use into ~/.cache/vqgrasp) with half the training
# images labelled, evaluated on the held-out images with the Cornell rectangle metric. Results
# land in out/main: the checkpoint, the loss curve (loss.png), per-image scores and overlay PNGs
# of the detected grasps and the Q / angle / width maps.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/main
mkdir -p "$out"
build/bin/train_rggcnn2 --model rggcnn2 --labelled-ratio "${VQG_LABELLED_RATIO:-0.5}" \
  --pretrain-epochs "${VQG_PRETRAIN_EPOCHS:-3}" --epochs "${VQG_EPOCHS:-8}" --augment \
  --out "$out/rggcnn2"
if [ -x build/bin/evaluate_iou ]; then
  build/bin/evaluate_iou --checkpoint "$out/rggcnn2/best.safetensors" --out "$out/evaluation" |
    tee "$out/evaluation.txt"
fi
echo "main job: results in $out (loss curve: $out/rggcnn2/loss.png)"
