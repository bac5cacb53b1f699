#!/usr/bin/env bash
# Adapting the default model to each new user (docs/evaluation.md): the ten
# people of `midhmi eval-online` (subjects 11-15 of seeds 4242 and 4343),
# each with a second, labelled session (another donning of the armband,
# 2 x 8 s per grasp) that adapts the model with `midhmi train --init`; the
# first session is decoded by the model as shipped and by the adapted one.
#   scripts/eval-adaptation.sh [BUILD_DIR] [MODEL] [OUT_DIR] [TRAIN_OPTIONS...]
set -euo pipefail
build=${1:-build}
model=${2:-models/default-midhmi.safetensors}
out=${3:-eval-adaptation}
shift $(( $# < 3 ? $# : 3 ))
train_options=("$@")
[ ${#train_options[@]} -eq 0 ] && train_options=(--epochs 10 --force-epochs 4 --zupt-epochs 2)
midhmi="$build/midhmi"
mkdir -p "$out"
for seed in 4242 4343; do
  "$midhmi" simulate --out "$out/sim$seed" --profile midhmi --subjects 5 --first-subject 11 --sessions 2 --seed "$seed" \
    --repetitions 2 --grasp-s 8 --rest-s 3 --quiet
  for s in 11 12 13 14 15; do
    person="$out/sim$seed/S$s"
    "$midhmi" decode --model "$model" --recording "${person}_session1.h5" --out /dev/null \
      --metrics "$out/shipped_${seed}_S$s.json" 2> /dev/null
    "$midhmi" train --init "$model" --train "${person}_session2.h5" --out "$out/adapted_${seed}_S$s.safetensors" \
      --quiet --no-baselines --seed 1 --threads 2 "${train_options[@]}"
    "$midhmi" decode --model "$out/adapted_${seed}_S$s.safetensors" --recording "${person}_session1.h5" --out /dev/null \
      --metrics "$out/adapted_${seed}_S$s.json" 2> /dev/null
  done
done

python3 - "$out" <<'PY'
import glob, json, statistics, sys
out = sys.argv[1]
def figures(path):
    m = json.load(open(path))
    ok = sum(v["successes"] for v in m["grasp_success"].values())
    n = sum(v["attempts"] for v in m["grasp_success"].values())
    return m["CA"], ok, n, m["grip_command_all"]["R2"]
rows = {}
for kind in ("shipped", "adapted"):
    rows[kind] = [figures(p) for p in sorted(glob.glob(f"{out}/{kind}_*.json"))]
def ms(values, scale=1.0):
    values = [scale * v for v in values]
    return f"{statistics.mean(values):.1f} ± {statistics.stdev(values):.1f}" if len(values) > 1 else f"{values[0]:.1f}"
print(f"| figure ({len(rows['shipped'])} people) | as shipped | adapted to each person |")
print("|---|---:|---:|")
print("| gesture CA, debounced (%) | " + " | ".join(ms([r[0] for r in rows[k]], 100) for k in rows) + " |")
print("| grasp success | " + " | ".join(f"{sum(r[1] for r in rows[k])} / {sum(r[2] for r in rows[k])}" for k in rows) + " |")
grasps = ["CG", "SG", "LG", "HG", "PP", "TP", "LP"]
def per_grasp(kind):
    ms_ = [json.load(open(p))["grasp_success"] for p in sorted(glob.glob(f"{out}/{kind}_*.json"))]
    return " ".join(str(sum(m[g]["successes"] for m in ms_ if g in m)) for g in grasps)
print("| grasp success " + " ".join(grasps) + f" (of {2 * len(rows['shipped'])}) | " + " | ".join(per_grasp(k) for k in rows) + " |")
print("| grip command R2, grasp windows | " + " | ".join(
    f"{statistics.mean(r[3] for r in rows[k]):.2f}" for k in rows) + " |")
PY
