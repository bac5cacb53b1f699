#!/usr/bin/env bash
# What the operator's console costs `midhmi serve` (docs/performance.md,
# "The console"): the loopback run of scripts/serve-latency.sh (replay at
# real time into serve, TCP, commands to a file), without a console and
# with one whose event stream a client reads the whole time (curl, as a
# browser would, without the browser's own work). Prints, per run, serve's
# CPU seconds (user + system), its wall time and its latency p50 / p99.
#   scripts/console-cost.sh [BUILD_DIR] [MODEL] [RUNS] [WORK_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-models/default-midhmi.safetensors}
runs=${3:-3}
work=${4:-$(mktemp -d)}
midhmi="$build/midhmi"
mkdir -p "$work"
"$midhmi" simulate --out "$work/sim" --profile midhmi --subjects 1 --sessions 1 --grasp-s 2 --rest-s 0.5 --quiet
recording="$work/sim/S01_session1.h5"

run() {  # NAME SERVE_OPTIONS...
  local name=$1
  shift
  /usr/bin/time -f "%U %S %e" -o "$work/$name.time" "$midhmi" serve --model "$model" --emg tcp-listen://127.0.0.1:7400 \
    --hand-imu tcp-listen://127.0.0.1:7401 --forearm-imu tcp-listen://127.0.0.1:7402 --commands "file://$work/$name.jsonl" \
    --idle-exit 2 --quiet "$@" 2> "$work/$name.err" &
  local serve=$! reader=""
  sleep 1
  if [ $# -gt 0 ]; then
    curl -sN "http://127.0.0.1:8080/events" > "$work/$name.events" &
    reader=$!
  fi
  "$midhmi" replay --recording "$recording" --to tcp://127.0.0.1:7400 --speed 1 > /dev/null 2> "$work/$name.replay.err"
  wait "$serve"
  [ -n "$reader" ] && { kill "$reader" 2> /dev/null || true; wait "$reader" 2> /dev/null || true; }
  read -r user sys wall < "$work/$name.time"
  local summary
  summary=$(grep latency_p50_ms "$work/$name.err" | tail -1)
  echo "$name: cpu_s=$(awk "BEGIN { print $user + $sys }") wall_s=$wall $(grep -o -E '(windows|latency_p50_ms|latency_p99_ms)=[0-9.]+' <<< "$summary" | tr '\n' ' ')" \
       "${reader:+events_kB=$(( $(stat -c %s "$work/$name.events") / 1000 ))}"
}

for i in $(seq "$runs"); do
  run "plain-$i"
  run "console-$i" --console 127.0.0.1:8080
done
