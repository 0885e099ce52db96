#!/usr/bin/env bash
# The main job of the README: set-up and build, then RGGCNN2 trained on the built-in synthetic
# Cornell-format data (generated on first use into ~/.cache/vqgrasp) with half the training
# images labelled, evaluated on the held-out images with the Cornell rectangle metric from its
# best-on-validation checkpoint. Results land in out/main: the checkpoints, the loss and
# validation curves (loss.png), per-image scores and overlay PNGs of the detected grasps and the
# Q / angle / width maps. The last line printed is the accuracy. Its phase 1 runs at 1e-3, not the
# tool's 3e-4: on this synthetic data and budget 1e-3 is what was measured (docs/accuracy.md §4,
# §8, §13). VQG_SEED (default 0) seeds the weights, the split into labelled and validation
# images and the batches.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/main
mkdir -p "$out"
build/bin/train_rggcnn2 --model rggcnn2 --labelled-ratio "${VQG_LABELLED_RATIO:-0.5}" \
  --pretrain-epochs "${VQG_PRETRAIN_EPOCHS:-3}" --epochs "${VQG_EPOCHS:-18}" \
  --pretrain-lr 1e-3 --batches-per-epoch "${VQG_BATCHES_PER_EPOCH:-50}" --augment \
  --crop "${VQG_CROP:-128}" \
  --size "${VQG_SIZE:-128}" --seed "${VQG_SEED:-0}" \
  --out "$out/rggcnn2"
build/bin/evaluate_iou --checkpoint "$out/rggcnn2" --out "$out/evaluation" >"$out/evaluation.txt"
echo "main job: results in $out (loss and validation curves: $out/rggcnn2/loss.png, overlays:" \
  "$out/evaluation/overlays)"
echo "main job: RGGCNN2 on the held-out synthetic images: $(tail -n 1 "$out/evaluation.txt")"
