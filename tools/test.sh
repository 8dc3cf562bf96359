#!/usr/bin/env bash
# Builds and runs every test in both configurations: Release with warnings as errors, then
# Debug with AddressSanitizer + UndefinedBehaviorSanitizer. Pass "release" or "asan" to run one.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
which="${1:-all}"
jobs="$(nproc)"
run() { # build-dir, cmake args...
  local dir="$1"; shift
  cmake -S . -B "$dir" -DJT_WERROR=ON "$@"
  cmake --build "$dir" -j"$jobs"
  ctest --test-dir "$dir" --output-on-failure -j"$jobs"
}
if [ "$which" = all ] || [ "$which" = release ]; then
  run build -DCMAKE_BUILD_TYPE=Release
fi
if [ "$which" = all ] || [ "$which" = asan ]; then
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run build-asan -DCMAKE_BUILD_TYPE=Debug -DJT_SANITIZE=ON -DJT_BUILD_BENCH=OFF
fi
