#!/usr/bin/env bash
# Peak memory and time of `midhmi train` on N simulated people
# (docs/training.md, "Memory"): the 64-channel recipe of `make
# default-models` (seed 101, two sessions a person, 10 s grasps), N people
# training, one validating and one testing, one epoch of each network.
#   scripts/train-memory.sh N [--scratch] [BUILD_DIR] [WORK_DIR]
# TRAIN_OPTIONS adds options to the command (e.g. TRAIN_OPTIONS=--no-baselines).
# Prints the peak resident set size (/usr/bin/time -v) and the wall time.
# The simulation (about 58 MB a session) is kept in WORK_DIR for reruns.
set -euo pipefail
n=$1
scratch=""
[ "${2:-}" = "--scratch" ] && { scratch=1; shift; }
build=${2:-build}
work=${3:-${TMPDIR:-/tmp}/midhmi-train-memory}
midhmi="$build/midhmi"
people=$((n + 2))
data="$work/sim"
# A simulation of at least N + 2 people is reused (person k is the same whatever the count).
if [ "$(cat "$work/people" 2>/dev/null || echo 0)" -lt "$people" ]; then
  rm -rf "$data"
  mkdir -p "$work"
  "$midhmi" simulate --out "$data" --profile midhmi --subjects "$people" --sessions 2 --grasp-s 10 --rest-s 3 --seed 101 --quiet
  echo "$people" > "$work/people"
fi
sessions() {  # the two sessions of each person, comma-separated
  local list=""
  for s in "$@"; do list+="${list:+,}$data/S${s}_session1.h5,$data/S${s}_session2.h5"; done
  echo "$list"
}
extra=()
if [ -n "$scratch" ]; then
  mkdir -p "$work/scratch"
  extra=(--scratch "$work/scratch")
fi
/usr/bin/time -v "$midhmi" train --train "$(sessions $(seq -f %02g 1 "$n"))" --val "$(sessions "$(printf %02d $((n + 1)))")" \
  --test "$(sessions "$(printf %02d $((n + 2)))")" --out "$work/model.safetensors" \
  --fe-blocks 1 --lstm-hidden 32 --epochs 1 --force-epochs 1 --zupt-epochs 1 \
  --augment-gain 0.3 --augment-electrode-shift 1 --seed 1 --threads 2 --quiet "${extra[@]}" ${TRAIN_OPTIONS:-} 2>&1 |
  grep -E "Maximum resident|Elapsed \(wall|error"
