#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, ASan + UBSan, -O1 -g) in build-fuzz and runs
# each for JT_FUZZ_SECONDS seconds (default 12), JT_FUZZ_JOBS at a time (default 2), from a
# scratch copy of its seed corpus and kept regressions (nothing is written into the repository).
# Prints per target the executions, executions per second, coverage (libFuzzer's cov: edges and
# ft: features at the end) and the corpus size reached; exits 1 when any target crashed, leaked,
# timed out or ran out of memory, naming the reproducer (kept in build-fuzz/fuzz-artifacts/;
# replay it with build-fuzz/fuzz/fuzz_<target> FILE, then keep it as fuzz/regressions/<target>/
# NAME once fixed: fuzz/README.md). Arguments, if any, name the targets to run (default all).
#   JT_FUZZ_SECONDS=300 bash tools/fuzz.sh cfg units
# JT_FUZZ_NO_BUILD=1 skips the build; JT_FUZZ_BIN names the folder of the programs (default
# build-fuzz/fuzz), JT_FUZZ_ARTIFACTS where reproducers and logs go.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
secs="${JT_FUZZ_SECONDS:-12}"
jobs="${JT_FUZZ_JOBS:-2}"
build="${JT_FUZZ_BUILD:-build-fuzz}"
command -v clang >/dev/null || { echo "fuzz: clang is not installed (fuzz/README.md)" >&2; exit 2; }
probe="$(mktemp -d)"
cat >"$probe/p.c" <<'EOF'
#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { return d != NULL && n > 1; }
EOF
if ! clang -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" 2>/dev/null; then
  rm -rf "$probe"
  echo "fuzz: clang cannot link libFuzzer with ASan + UBSan: install libclang-rt-14-dev" >&2
  exit 2
fi
rm -rf "$probe"

start=$(date +%s)
if [ "${JT_FUZZ_NO_BUILD:-0}" != 1 ]; then
  CC=clang cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-O1 -g" \
    -DJT_FUZZ=ON -DJT_BUILD_TESTS=OFF -DJT_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" >/dev/null
fi
# the programs run (JT_FUZZ_BIN: a copy, so a long run survives a rebuild of build-fuzz)
bin="${JT_FUZZ_BIN:-$root/$build/fuzz}"
built=$(date +%s)

if [ $# -gt 0 ]; then
  targets="$*"
else
  targets="$(cd fuzz/corpus && ls)"
fi
scratch="$(mktemp -d "${TMPDIR:-/tmp}/jt-fuzz-run.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
artifacts="${JT_FUZZ_ARTIFACTS:-$root/$build/fuzz-artifacts}"
mkdir -p "$artifacts"

# The largest input worth trying: a little above the largest seed of the kind.
max_len() {
  case "$1" in
    units) echo 64 ;;
    pose | angle_table | trim_table | samples_csv) echo 2048 ;;
    *) echo 8192 ;;
  esac
}
dict() {
  case "$1" in
    cfg | envelope | drop_case | fly_case | heli | polar_job | cfd_job | clear_case | camera)
      echo "-dict=$root/fuzz/yaml.dict" ;;
  esac
}

run_one() { # target
  local t="$1" w="$scratch/$1"
  mkdir -p "$w/corpus" "$w/tmp"
  cp "$root/fuzz/corpus/$t/"* "$w/corpus/"
  if [ -d "$root/fuzz/regressions/$t" ] && [ -n "$(ls -A "$root/fuzz/regressions/$t")" ]; then
    cp "$root/fuzz/regressions/$t/"* "$w/corpus/"
  fi
  local t0
  t0=$(date +%s)
  # shellcheck disable=SC2046
  (cd "$w" && JT_FUZZ_TMP="$w/tmp" \
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin/fuzz_$t" -max_total_time="$secs" -print_final_stats=1 \
      -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 $(dict "$t") \
      -artifact_prefix="$w/" corpus >"$w/log" 2>&1; echo $? >"$w/rc") || true
  echo $(($(date +%s) - t0)) >"$w/secs"
}
export -f run_one max_len dict
export root build bin secs scratch
printf '%s\n' $targets | xargs -P "$jobs" -I{} bash -c 'run_one {}'
done_at=$(date +%s)

failed=0
printf '%-12s %6s %10s %8s %6s %6s %7s  %s\n' target secs execs exec/s cov ft corpus result
for t in $targets; do
  w="$scratch/$t"
  rc="$(cat "$w/rc" 2>/dev/null || echo 99)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$w/log" | tail -1)"
  eps="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$w/log" | tail -1)"
  last="$(grep -E '^#[0-9]+.*cov: ' "$w/log" | tail -1 || true)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p' <<<"$last")"
  result=ok
  if [ "$rc" != 0 ]; then
    failed=1
    art="$(ls "$w"/crash-* "$w"/leak-* "$w"/timeout-* "$w"/oom-* 2>/dev/null | head -1 || true)"
    if [ -n "$art" ]; then
      cp "$art" "$artifacts/$t-$(basename "$art")"
      result="FAILED (rc $rc): reproducer $artifacts/$t-$(basename "$art")"
    else
      result="FAILED (rc $rc), no reproducer written"
    fi
    cp "$w/log" "$artifacts/$t.log"
    result="$result; log $artifacts/$t.log"
  fi
  ran="$(cat "$w/secs" 2>/dev/null || echo ?)" # wall seconds: fewer when it stopped on a crash
  printf '%-12s %6s %10s %8s %6s %6s %7s  %s\n' "$t" "$ran" "${execs:-?}" "${eps:-?}" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
done
echo "fuzz: build $((built - start)) s, runs $((done_at - built)) s (${jobs} at a time)," \
  "total $((done_at - start)) s"
exit "$failed"
