#!/usr/bin/env bash
# The live decision on real recordings (docs/evaluation.md): per subject of
# the Myo Armband Dataset's evaluation group, ADF-Net (sEMG only, 260 ms
# windows every 50 ms, 30 epochs) trained on `training0`, then `Test0` and
# `Test1` decoded through the Decoder with each gesture policy, as a user
# decodes a recording (`midhmi decode --metrics`).
#   scripts/eval-decode-myo.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
data=${2:-../shared/data/myo-armband-evaluation}
out=${3:-eval-decode-myo}
midhmi="$build/midhmi"
if [ ! -d "$data" ]; then
  echo "eval-decode-myo: $data is absent: nothing to evaluate" >&2
  exit 0
fi
mkdir -p "$out/models" "$out/metrics"
"$midhmi" import myo-armband-dataset "$data" --out "$out/recordings" > /dev/null
# name: the decoder options of each policy compared
policies=("evidence:" "evidence-no-margin:--evidence-margin 0" "debounce:--gesture-policy debounce"
          "paper:--gesture-policy debounce --regrasp-debounce 3")
for train in "$out"/recordings/*_training0.h5; do
  subject=$(basename "$train" _training0.h5)
  "$midhmi" train --train "$train" --out "$out/models/$subject.safetensors" --fusion emg_only --no-force --no-stationarity \
    --window 0.26 --step 0.05 --epochs 30 --threads 2 --seed 1 --quiet --no-baselines > /dev/null
  for session in Test0 Test1; do
    for p in "${policies[@]}"; do
      # shellcheck disable=SC2086  # the options are words
      "$midhmi" decode --model "$out/models/$subject.safetensors" --recording "$out/recordings/${subject}_$session.h5" \
        --out /dev/null --metrics "$out/metrics/${subject}_${session}_${p%%:*}.json" ${p#*:} 2> /dev/null
    done
  done
done

python3 - "$out" <<'PY'
import glob, json, statistics, sys
out = sys.argv[1]
policies = ["evidence", "evidence-no-margin", "debounce", "paper"]
def ms(values):
    return f"{100 * statistics.mean(values):.1f} ± {100 * statistics.stdev(values):.1f} %"
subjects = sorted({p.split("/")[-1].split("_")[0] for p in glob.glob(f"{out}/metrics/*_Test0_evidence.json")})
print(f"| decision ({len(subjects)} subjects) | Test0 CA | Test1 CA | gestures caught (of the 6 non-neutral, 4 cycles, both sessions) |")
print("|---|---:|---:|---:|")
m = lambda s, t, p: json.load(open(f"{out}/metrics/{s}_{t}_{p}.json"))
print("| arg-max of each window | " + " | ".join(ms([m(s, t, "evidence")["CA_argmax"] for s in subjects]) for t in ("Test0", "Test1")) + " | |")
for p in policies:
    caught = attempts = 0
    for s in subjects:
        for t in ("Test0", "Test1"):
            for g in m(s, t, p)["grasp_success"].values():
                caught += g["successes"]
                attempts += g["attempts"]
    print(f"| {p} | " + " | ".join(ms([m(s, t, p)["CA"] for s in subjects]) for t in ("Test0", "Test1")) + f" | {caught} / {attempts} |")
PY
