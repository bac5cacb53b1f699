#!/usr/bin/env bash
# Builds the pre-trained MYO gesture models (docs/training.md,
# docs/evaluation.md) bit for bit from the Myo Armband Dataset's
# pre-training group: 22 people who are not the evaluation group.
#   scripts/pretrain-myo.sh [BUILD_DIR] [OUT_DIR] [DATA_DIR]
# OUT_DIR (default BUILD_DIR/pretrained) receives
#   myo-pretrained-75ms.safetensors   (the paper's 75 ms windows every 37.5 ms)
#   myo-pretrained-260ms.safetensors  (the data set's 260 ms windows every 25 ms)
# and their metrics, and SHA256SUMS: a second run into the same folder
# fails when its models differ from the first's. The data are GPL-3.0 (their README): the models made
# from them are not part of midhmi and are never committed. The same
# binary, seed and thread count give the same files.
set -euo pipefail
build=${1:-build}
out=${2:-$build/pretrained}
data=${3:-../shared/data/myo-armband-pretraining}
midhmi="$build/midhmi"
recordings="$out/recordings"
[ -x "$midhmi" ] || { echo "pretrain-myo.sh: $midhmi not found (build midhmi_cli first)" >&2; exit 2; }
[ -d "$data" ] || { echo "pretrain-myo.sh: $data: no such folder (the Myo Armband Dataset's pre-training part)" >&2; exit 2; }
mkdir -p "$recordings"

# One recording per person: the 28 repetitions of training0 joined with 1 s gaps.
"$midhmi" import myo-armband-dataset "$data" --out "$recordings"

# ADF-Net emg_only on all 22 people at once; validation from the last 20 %
# of every repetition; the training recipe of docs/training.md.
train() {  # NAME WINDOW STEP
  "$midhmi" train --train "$recordings" --out "$out/myo-pretrained-$1.safetensors" --metrics "$out/myo-pretrained-$1.metrics.json" \
    --fusion emg_only --no-force --no-stationarity --no-baselines --window "$2" --step "$3" \
    $PRETRAIN_OPTIONS --seed 1 --threads 2 --quiet
  echo "pretrain-myo.sh: wrote $out/myo-pretrained-$1.safetensors"
}
# Percentile ranges (1st-99th) so that no artefact sets a channel's range,
# and every person mapped onto the pooled range by their own: the parent
# then sees each new user as the adaptation will show them (normalised by
# their own range). Chosen by measurement (docs/training.md).
PRETRAIN_OPTIONS="--epochs 30 --norm-percentiles 1,99 --normalise-per-recording"
train 75ms 0.075 0.0375
train 260ms 0.26 0.025

# Bit for bit: a second build into the same folder must give the same files.
sums="$out/SHA256SUMS"
( cd "$out" && sha256sum myo-pretrained-75ms.safetensors myo-pretrained-260ms.safetensors ) > "$sums.new"
if [ -e "$sums" ]; then
  if cmp -s "$sums" "$sums.new"; then
    echo "pretrain-myo.sh: the same bytes as the previous build ($sums)"
  else
    echo "pretrain-myo.sh: the models differ from the previous build's ($sums):" >&2
    diff "$sums" "$sums.new" >&2 || true
    exit 1
  fi
fi
mv "$sums.new" "$sums"
