#!/usr/bin/env bash
# The API documentation of the runtime library's public headers (docs/Doxyfile).
#   scripts/api-docs.sh OUT_DIR           HTML into OUT_DIR/html (`make docs`)
#   scripts/api-docs.sh --check OUT_DIR   the same, and fails, listing them, on any
#                                         warning: an undocumented public
#                                         declaration or a broken doc comment
# Exits 77 (the api_docs test's skip code) when doxygen is not installed.
set -euo pipefail
check=0
if [[ "${1:-}" == --check ]]; then check=1; shift; fi
out=${1:?usage: scripts/api-docs.sh [--check] OUT_DIR}
if ! command -v doxygen >/dev/null; then
  echo "api-docs.sh: doxygen is not installed (scripts/install-deps.sh installs it)" >&2
  exit 77
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$(dirname "$0")/.."
log="$out/doxygen-warnings.log"
{
  cat docs/Doxyfile
  echo "OUTPUT_DIRECTORY = \"$out\""
  echo "WARN_LOGFILE = \"$log\""
  if [[ $check -eq 1 ]]; then echo "WARN_AS_ERROR = FAIL_ON_WARNINGS"; fi
} | doxygen - >/dev/null || status=$?
if [[ -s "$log" ]]; then
  sed "s|^$PWD/||" "$log" >&2
  echo "api-docs.sh: $(grep -cE ': (warning|error): ' "$log") Doxygen warnings (above)" >&2
  [[ $check -eq 1 ]] && exit 1
fi
[[ ${status:-0} -eq 0 ]] || exit "$status"
echo "api-docs.sh: $out/html/index.html"
