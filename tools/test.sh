#!/usr/bin/env bash
# Builds and runs every test in three configurations: Release with warnings as errors; Debug with
# AddressSanitizer + UndefinedBehaviorSanitizer (compiled at -O1, CMakeLists.txt); Debug under
# valgrind memcheck (reads of uninitialised memory, which the sanitizers miss). Pass "release",
# "asan" or "valgrind" to run one.
# The valgrind pass runs ctest -LE slow, to keep CI under 30 minutes: the tests labelled slow
# (tests/CMakeLists.txt: JT_SLOW_TESTS) are the longest in Release already and 20-50 times longer
# under memcheck. Seven of them are numeric runs memcheck never ran (JT_MEMCHECK_NATIVE) and
# install.test_install runs no program of ours under it; the label leaves out the other two,
# test_bad_inputs (every bad input through jettison) and test_cfd_openfoam (a real OpenFOAM
# run), which the Release pass still runs in full, and the ASan + UBSan pass too. Every other test
# still runs under memcheck.
# memcheck runs without --track-origins (half the time; an uninitialised read is found all the
# same): to see where a reported value came from, rebuild the pass with -DJT_VALGRIND_ORIGINS=ON
# and run the failing test again.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
which="${1:-all}"
jobs="$(nproc)"
ctest_args=() # what a pass adds to its ctest command
run() { # build-dir, cmake args...
  local dir="$1"; shift
  cmake -S . -B "$dir" -DJT_WERROR=ON "$@"
  cmake --build "$dir" -j"$jobs"
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 1500 "${ctest_args[@]}"
}
if [ "$which" = all ] || [ "$which" = release ]; then
  # the program on the shared library (public API only; shared.test_shared), the tests on the
  # static one (they reach private functions)
  run build -DCMAKE_BUILD_TYPE=Release -DJT_SHARED=ON
fi
if [ "$which" = all ] || [ "$which" = asan ]; then
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run build-asan -DCMAKE_BUILD_TYPE=Debug -DJT_SANITIZE=ON -DJT_BUILD_BENCH=OFF
fi
if [ "$which" = all ] || [ "$which" = valgrind ]; then
  ctest_args=(-LE slow)
  OPENBLAS_NUM_THREADS=1 run build-valgrind -DCMAKE_BUILD_TYPE=Debug -DJT_VALGRIND=ON \
    -DJT_BUILD_BENCH=OFF
fi
