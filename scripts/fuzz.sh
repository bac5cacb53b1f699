#!/usr/bin/env bash
# Builds midhmi's libFuzzer targets (fuzz/) with clang in build-fuzz/ and
# runs each for SECONDS (default 60), printing the executions and findings
# per target. Usage:
#   scripts/fuzz.sh [SECONDS]          all targets
#   scripts/fuzz.sh SECONDS lpbus csv  some of them
#   FUZZ_RUNS=10000000 scripts/fuzz.sh 0 lpbus   until 10 million executions
#                                      (SECONDS 0: no time limit)
# Environment: JOBS (build parallelism, default nproc), MIDHMI_FUZZ_BUILD
# (build folder, default build-fuzz). Each target runs in libFuzzer's fork
# mode, so a finding does not stop it: every input that crashed, leaked,
# timed out or ran out of memory is saved under build-fuzz/findings/<target>/
# and the script exits 1. The corpus grows in build-fuzz/corpus/<target>/ across
# runs; seeds are written by fuzz_seeds into build-fuzz/seeds/<target>/.
set -euo pipefail

seconds=${1:-60}
shift || true
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MIDHMI_FUZZ_BUILD:-$root/build-fuzz}
jobs=${JOBS:-$(nproc)}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 2; }
runs=${FUZZ_RUNS:-}
[[ -z "$runs" || "$runs" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: FUZZ_RUNS must be a whole number, not '$runs'" >&2; exit 2; }
[[ "$seconds" -gt 0 || -n "$runs" ]] || { echo "fuzz.sh: SECONDS 0 (no time limit) needs FUZZ_RUNS" >&2; exit 2; }
# libFuzzer's fork mode stops once a job ends past -runs executions.
run_limit=()
[[ -n "$runs" ]] && run_limit=(-runs="$runs")

"$root/scripts/install-deps.sh" --fuzz

mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMIDHMI_FUZZ=ON -DMIDHMI_BUILD_TESTS=OFF -DMIDHMI_BUILD_BENCH=OFF -DMIDHMI_BUILD_EXAMPLES=OFF -DMIDHMI_BUILD_CLI=OFF \
  >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$jobs" --target fuzz_all

targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for f in "$root"/fuzz/fuzz_*.cpp; do
    n=$(basename "$f" .cpp)
    targets+=("${n#fuzz_}")
  done
fi

rm -rf "$build/seeds"
"$build/fuzz/fuzz_seeds" "$build/seeds"

# Small inputs for the byte-stream parsers; recordings are HDF5 files of a
# few tens of kilobytes, kept under the target's own 128 KiB cap.
max_len() { case "$1" in recording) echo 131072 ;; *) echo 4096 ;; esac; }

# HDF5's own leaks on corrupt files are not midhmi's (fuzz/lsan.supp says
# why). HDF5 also mallocs sizes read from corrupt metadata (up to 2^63) and
# handles the NULL that glibc returns; ASan would report the request
# instead, so it returns NULL as glibc does. (operator new still reports.)
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export ASAN_OPTIONS="allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
# A UBSan report without a stack could not be told apart.
export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

# Whose bug a finding is: the first stack frame that is neither a sanitizer,
# libFuzzer nor libc. libhdf5 1.10 (Debian 12) trusts sizes and indices in a
# damaged file's metadata (its checks are debug-build assertions); midhmi
# refuses what it can see before HDF5 does (docs/recording-format.md,
# "Damaged files"), and the rest is reported apart, in findings/<target>/libhdf5/,
# without failing the run.
# Interceptors (malloc, strdup, memcpy, ...) are the sanitizers' stand-ins
# for libc, compiled into the fuzz target: their caller is the owner.
first_frame() {
  grep -E '^ +#[0-9]+ ' |
    grep -vE '__interceptor_|__asan|__sanitizer|__ubsan|fuzzer::|libc\.so|/sysdeps/|in (malloc|calloc|realloc|free|mem[a-z]*|str[a-z]*|wcs[a-z]*) |in operator (new|delete)' |
    head -1 || true
}
# What a finding of midhmi's is, printed with the table: CI keeps the log's
# tail, not the inputs, so the kind and where it happened are printed here.
describe() {
  echo "  $1: $(grep -m1 -E 'ERROR: |runtime error: ' <<<"$2" | sed -E 's/^==[0-9]+== ?//')"
  grep -E '^ +#[0-9]+ ' <<<"$2" | grep -vE '__sanitizer|__asan|fuzzer::' | head -6 | sed -E 's/ \(BuildId: [0-9a-f]+\)//; s/^ +/    /'
}

printf '%-12s %14s %9s %8s  %s\n' target executions findings libhdf5 status
total_findings=0
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [[ -x "$bin" ]] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
  corpus="$build/corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  dirs=("$corpus")
  [[ -d "$build/seeds/$t" ]] && dirs+=("$build/seeds/$t")
  [[ -d "$root/fuzz/corpus/$t" ]] && dirs+=("$root/fuzz/corpus/$t")
  log="$build/fuzz_$t.log"
  touch "$log.start"
  # Fork mode keeps fuzzing after a finding (each is saved) for the whole
  # time; -timeout bounds one input's time: a slower input is a finding too.
  "$bin" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -max_total_time="$seconds" "${run_limit[@]}" -rss_limit_mb=2048 \
    -timeout=10 -max_len="$(max_len "$t")" -artifact_prefix="$findings/" "${dirs[@]}" >"$log" 2>&1 || true
  # The last status line: "#275929: cov: 1554 ... oom/timeout/crash: 0/0/0 time: 15s ..."
  status_line=$(grep -E '^#[0-9]+: cov:' "$log" | tail -1 || true)
  execs=$(sed -E 's/^#([0-9]+):.*/\1/' <<<"$status_line")
  kinds=$(grep -oE 'oom/timeout/crash: [0-9]+/[0-9]+/[0-9]+' <<<"$status_line" | cut -d' ' -f2 || true)
  found=0
  hdf5=0
  flaky=0
  details=""
  while IFS= read -r input; do
    # Each input runs alone, bounded as in the fuzzing run, up to three
    # times: libhdf5 reads uninitialised memory on some damaged files, so
    # one run may fail inside it, the next run out of memory (whose report
    # is a heap profile, not the culprit) or not at all. One failure inside
    # libhdf5 makes the input libhdf5's. A time-out or crash that does not
    # happen again when the input runs alone came from state that earlier
    # inputs left in the process (HDF5 keeps files it failed to close):
    # kept apart, in not-reproduced/.
    owner="" first_report=""
    for _ in 1 2 3; do
      report=$(timeout 60 "$bin" -runs=1 -timeout=10 -rss_limit_mb=2048 "$input" 2>&1) && continue
      [[ -z "$first_report" ]] && first_report=$report
      if grep -q 'libhdf5' <<<"$(first_frame <<<"$report")"; then owner=libhdf5; break; fi
      owner=midhmi
    done
    if [[ -z "$owner" ]]; then
      mkdir -p "$findings/not-reproduced"
      mv "$input" "$findings/not-reproduced/"
      flaky=$((flaky + 1))
    elif [[ $owner == libhdf5 ]]; then
      mkdir -p "$findings/libhdf5"
      mv "$input" "$findings/libhdf5/"
      hdf5=$((hdf5 + 1))
    else
      found=$((found + 1))
      details+="$(describe "$(basename "$input")" "$first_report")"$'\n'
    fi
  done < <(find "$findings" -maxdepth 1 -type f -newer "$log.start")
  total_findings=$((total_findings + found))
  status="oom/timeout/crash ${kinds:-?}"
  [[ $found -gt 0 ]] && status="$status; inputs in $findings, log $log"
  [[ $hdf5 -gt 0 ]] && status="$status; inside libhdf5: $findings/libhdf5"
  [[ $flaky -gt 0 ]] && status="$status; $flaky not reproduced alone: $findings/not-reproduced"
  printf '%-12s %14s %9s %8s  %s\n' "$t" "${execs:-?}" "$found" "$hdf5" "$status"
  printf '%s' "$details"
done
[[ $total_findings -eq 0 ]]
