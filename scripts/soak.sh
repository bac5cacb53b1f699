#!/usr/bin/env bash
# The soak run of docs/performance.md ("Soak"): midhmi serve fed a session
# streamed over and over for SECONDS (default 3600) of session time, at the
# devices' pace (SPEED 1) or SPEED times faster with --clock device; prints
# serve's resident memory after the warm-up and its growth, its open
# descriptors, the latency p99 of the first and last quarter, and exits 1
# if a goal is missed. The suite runs the same test for 60 s.
# Usage: scripts/soak.sh [SECONDS] [SPEED]    (needs a build in build/)
set -euo pipefail
seconds=${1:-3600}
speed=${2:-1}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="$root/build/tests/test_soak"
[[ -x "$bin" ]] || { echo "soak.sh: no $bin: build first (cmake --build build)" >&2; exit 2; }
out=$(mktemp --suffix=.json)
trap 'rm -f "$out"' EXIT
status=0
MIDHMI_SOAK_S="$seconds" MIDHMI_SOAK_SPEED="$speed" "$bin" --gtest_filter='Soak.*' --gtest_output="json:$out" >&2 || status=$?
python3 - "$out" <<'PY'
import json, sys
for suite in json.load(open(sys.argv[1]))["testsuites"]:
    for t in suite["testsuite"]:
        keys = ["seconds", "speed", "windows", "rss_after_warm_up_kib", "rss_growth_kib", "fds_after_warm_up", "fd_growth",
                "p99_first_ms", "p99_last_ms"]
        print(" ".join(f"{k}={t[k]}" for k in keys if k in t), "result=" + ("passed" if not t.get("failures") else "FAILED"))
PY
exit "$status"
