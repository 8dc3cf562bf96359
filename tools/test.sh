#!/usr/bin/env bash
# Builds and runs every test in three configurations: Release with warnings as errors; Debug with
# AddressSanitizer + UndefinedBehaviorSanitizer; Debug under valgrind memcheck (reads of
# uninitialised memory, which the sanitizers miss). Pass "release", "asan" or "valgrind" to run
# one.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
which="${1:-all}"
jobs="$(nproc)"
run() { # build-dir, cmake args...
  local dir="$1"; shift
  cmake -S . -B "$dir" -DJT_WERROR=ON "$@"
  cmake --build "$dir" -j"$jobs"
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 1500
}
if [ "$which" = all ] || [ "$which" = release ]; then
  run build -DCMAKE_BUILD_TYPE=Release
fi
if [ "$which" = all ] || [ "$which" = asan ]; then
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run build-asan -DCMAKE_BUILD_TYPE=Debug -DJT_SANITIZE=ON -DJT_BUILD_BENCH=OFF
fi
if [ "$which" = all ] || [ "$which" = valgrind ]; then
  OPENBLAS_NUM_THREADS=1 run build-valgrind -DCMAKE_BUILD_TYPE=Debug -DJT_VALGRIND=ON \
    -DJT_BUILD_BENCH=OFF
fi
