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

# 64-channel armband: sixty-five simulated people, two sessions each, 10 s
# grasps; sixty people train, four validate and one tests, so that the
# validation and test figures are those of people the model never saw
# (the default is used on new people: docs/models.md). The windows are
# augmented with the armband turned by up to one electrode and per-channel
# gains. On ten unseen people, more training people lifted the arg-max CA
# from 80.9 % (ten people) to 86.2 % (twenty), 90.4 % (forty) and 92.1 %
# (sixty, in a run of the gesture network alone); seventy did no better
# over twenty unseen people and needed 21 GB to train (sixty: 16 GB); four
# validation people pick the epoch more surely than one (docs/evaluation.md).
"$midhmi" simulate --out "$data/midhmi" --profile midhmi --subjects 65 --sessions 2 --grasp-s 10 --rest-s 3 --seed 101 --quiet
sessions() {  # the two sessions of each person, comma-separated
  local list=""
  for s in "$@"; do list+="${list:+,}$data/midhmi/S${s}_session1.h5,$data/midhmi/S${s}_session2.h5"; done
  echo "$list"
}
# --baseline-windows 0: the shipped metrics fit LDA and the random forest on
# all 297 600 training windows (the baselines are in the metrics only).
"$midhmi" train --train $(sessions $(seq -f %02g 1 60)) --val $(sessions 61 62 63 64) \
  --test $(sessions 65) --out "$out/default-midhmi.safetensors" --metrics "$out/default-midhmi.metrics.json" \
  --fe-blocks 1 --lstm-hidden 32 --epochs 6 --force-epochs 8 --zupt-epochs 10 \
  --augment-gain 0.3 --augment-electrode-shift 1 --seed 1 --threads 2 --baseline-windows 0

# 8-channel MYO profile (200 Hz): the same protocol, the paper's network
# sizes, and the MYO's customary longer windows (260 ms every 50 ms): 75 ms
# is 15 samples at 200 Hz, too little for 8 channels (docs/models.md).
"$midhmi" simulate --out "$data/myo" --profile myo --subjects 4 --sessions 5 --grasp-s 10 --rest-s 3 --seed 102 --quiet
"$midhmi" train --data "$data/myo" --out "$out/default-myo.safetensors" --metrics "$out/default-myo.metrics.json" \
  --window 0.26 --step 0.05 --epochs 30 --force-epochs 10 --zupt-epochs 5 --seed 1 --threads 2

# What reaches the robot over ten people neither saw, with the Decoder's
# defaults: `midhmi demo` prints these figures beside its own session.
"$midhmi" eval-online --model "$out/default-midhmi.safetensors" --json "$out/default-midhmi.online.json" >/dev/null
# The same people, each adapted to without labels first (midhmi adapt on a
# second, unlabelled session of theirs).
"$midhmi" eval-online --model "$out/default-midhmi.safetensors" --adapt-statistics \
  --json "$out/default-midhmi.adapted.online.json" >/dev/null

rm -rf "$data"
