#!/usr/bin/env bash
# Keeps the seed corpora of fuzz/corpus/<target>/ (committed): merges what
# fuzzing found (build-fuzz/corpus/<target>/) into them with libFuzzer's
# -merge=1, which keeps the smallest set of inputs that reaches the same
# coverage. Run after scripts/fuzz.sh, which builds the targets and starts
# from these corpora. Inputs with names of their own (a finding's, kept as a
# regression) stay. Usage: scripts/fuzz-corpus.sh [TARGET...] (default: all)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MIDHMI_FUZZ_BUILD:-$root/build-fuzz}
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for f in "$root"/fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); targets+=("${n#fuzz_}"); done
fi
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export ASAN_OPTIONS="allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [[ -x "$bin" ]] || { echo "fuzz-corpus.sh: no $bin: run scripts/fuzz.sh first" >&2; exit 2; }
  kept="$root/fuzz/corpus/$t"
  fresh=$(mktemp -d)
  from=()
  [[ -d "$kept" ]] && from+=("$kept")
  [[ -d "$build/corpus/$t" ]] && from+=("$build/corpus/$t")
  [[ -d "$build/seeds/$t" ]] && from+=("$build/seeds/$t")
  max=4096; [[ $t == recording ]] && max=131072
  "$bin" -merge=1 -max_len=$max -timeout=10 -rss_limit_mb=2048 "$fresh" "${from[@]}" >"$build/merge_$t.log" 2>&1 ||
    { tail -5 "$build/merge_$t.log" >&2; exit 1; }
  # Inputs kept by name (what a finding was, e.g. csv/label-beyond-int) stay
  # whatever their coverage: libFuzzer names its own by their SHA-1.
  named=$(mktemp -d)
  [[ -d "$kept" ]] && find "$kept" -maxdepth 1 -type f ! -regex '.*/[0-9a-f]\{40\}' -exec cp {} "$named"/ \;
  rm -rf "$kept" && mkdir -p "$kept" && cp "$fresh"/* "$kept"/ 2>/dev/null || true
  cp "$named"/* "$kept"/ 2>/dev/null || true
  rm -rf "$fresh" "$named"
  echo "$t: $(ls "$kept" | wc -l) inputs, $(du -sb "$kept" | cut -f1) bytes"
done
