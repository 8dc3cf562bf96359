#!/usr/bin/env bash
# Static analysis that CI runs (.ci/run): cppcheck over the library and the program, with the
# checks chosen below; any finding fails. A false positive is suppressed in place, on the line
# before it, with the reason: /* cppcheck-suppress <id> ; why */.
#   warning      undefined behaviour, uninitialised reads, null dereferences, leaks, bad format
#                strings, wrong sizeof, mismatched allocation and deallocation
#   portability  code whose behaviour depends on the platform (pointer/int casts, shifts)
# Left out: style (taste, and many reports on correct code) and performance (none apply to C
# here). Third-party headers are not analysed (missingIncludeSystem).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cppcheck >/dev/null || { echo "analyse: cppcheck is not installed" >&2; exit 2; }
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
cppcheck --std=c11 --enable=warning,portability --inline-suppr --quiet \
  --suppress=missingIncludeSystem -I include -I src -j "$(nproc)" \
  --template='{file}:{line}: {severity}: {id}: {message}' src cli 2> "$out"
if grep -E ': (error|warning|portability):' "$out"; then
  echo "analyse: cppcheck found the above (tools/analyse.sh says how to suppress a false one)" >&2
  exit 1
fi
echo "analyse: cppcheck $(cppcheck --version | cut -d' ' -f2): clean (warning, portability)"
