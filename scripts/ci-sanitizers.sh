#!/usr/bin/env bash
# What CI runs after the unit tests (make test with MIDHMI_CI=1): a short
# libFuzzer smoke run of every parser target, and the unit tests of the
# modules that handle outside bytes and real-time state under AddressSanitizer
# and UndefinedBehaviorSanitizer (clang, build-asan/). Usage:
#   scripts/ci-sanitizers.sh [FUZZ_SECONDS]     (default 10 per target)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-10}
jobs=${JOBS:-$(nproc)}

"$root/scripts/fuzz.sh" "$seconds"

# The modules that parse files (key files too) and network bytes, and the decode path.
modules=(core drivers io transport decoder models nn geometry signal)
build="$root/build-asan"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMIDHMI_SANITIZE=ON -DMIDHMI_BUILD_BENCH=OFF -DMIDHMI_BUILD_EXAMPLES=OFF >"$build/configure-asan.log" 2>&1 ||
  { cat "$build/configure-asan.log" >&2; exit 1; }
cmake --build "$build" -j "$jobs" --target midhmi_cli $(printf 'test_%s ' "${modules[@]}")
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
labels=$(IFS='|'; echo "^(${modules[*]})\$")
ctest --test-dir "$build" -L "$labels" --output-on-failure -j "$jobs"
