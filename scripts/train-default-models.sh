#!/usr/bin/env bash
# Rebuilds the shipped default models (docs/models.md) bit for bit:
#   scripts/train-default-models.sh [BUILD_DIR] [OUT_DIR]
# Both are trained on SIMULATED subjects (midhmi simulate): they make the
# demo and the examples work out of the box; train on your own recordings
# for real use. The same seeds and thread count give the same files.
set -euo pipefail
build=${1:-build}
out=${2:-models}
midhmi="$build/midhmi"
data="$build/default-model-data"
mkdir -p "$out"

# 64-channel armband: subjects 1-4, five sessions each, 10 s grasps.
"$midhmi" simulate --out "$data/midhmi" --profile midhmi --subjects 4 --sessions 5 --grasp-s 10 --rest-s 3 --seed 101 --quiet
"$midhmi" train --data "$data/midhmi" --out "$out/default-midhmi.safetensors" --metrics "$out/default-midhmi.metrics.json" \
  --fe-blocks 1 --lstm-hidden 32 --epochs 15 --force-epochs 10 --zupt-epochs 10 --seed 1 --threads 2

# 8-channel MYO profile (200 Hz): the same protocol, the paper's network
# sizes, and the MYO's customary longer windows (260 ms every 50 ms): 75 ms
# is 15 samples at 200 Hz, too little for 8 channels (docs/models.md).
"$midhmi" simulate --out "$data/myo" --profile myo --subjects 4 --sessions 5 --grasp-s 10 --rest-s 3 --seed 102 --quiet
"$midhmi" train --data "$data/myo" --out "$out/default-myo.safetensors" --metrics "$out/default-myo.metrics.json" \
  --window 0.26 --step 0.05 --epochs 30 --force-epochs 10 --zupt-epochs 5 --seed 1 --threads 2

rm -rf "$data"
