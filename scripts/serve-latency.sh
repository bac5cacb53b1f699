#!/usr/bin/env bash
# The loopback latency of `midhmi serve` (docs/performance.md): `midhmi
# replay` at real time into `midhmi serve` on this machine, three link
# set-ups, each printing serve's summary line (latency p50 and p99 from the
# arrival of a window's last sEMG sample to its command being written).
#   scripts/serve-latency.sh [BUILD_DIR] [MODEL] [WORK_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-models/default-midhmi.safetensors}
work=${3:-$(mktemp -d)}
midhmi="$build/midhmi"
mkdir -p "$work"
"$midhmi" simulate --out "$work/sim" --profile midhmi --subjects 1 --sessions 1 --grasp-s 2 --rest-s 0.5 --quiet
recording="$work/sim/S01_session1.h5"

run() {  # NAME SCHEME SERVE_OPTIONS...: serve on ports 7400-7402, replay into them
  local name=$1 scheme=$2
  shift 2
  local listen=$scheme-listen
  [ "$scheme" = udp ] && listen=udp
  "$midhmi" serve --model "$model" --emg "$listen://127.0.0.1:7400" --hand-imu "$listen://127.0.0.1:7401" \
    --forearm-imu "$listen://127.0.0.1:7402" --commands "file://$work/$name.jsonl" --idle-exit 2 --quiet "$@" \
    2> "$work/$name.err" &
  local serve=$!
  sleep 1
  "$midhmi" replay --recording "$recording" --to "$scheme://127.0.0.1:7400" --speed 1 > /dev/null
  wait "$serve"
  local summary
  summary=$(grep latency_p50_ms "$work/$name.err" | tail -1)
  echo "$name: $(grep -o -E '(commands|windows|holds|latency_p50_ms|latency_p99_ms)=[0-9.]+' <<< "$summary" | tr '\n' ' ')"
}

run tcp tcp
run udp udp
run tcp-arrival-order tcp --merge-wait 0
