#!/usr/bin/env bash
# libFuzzer targets (tests/fuzz): builds them with clang-14 (-fsanitize=fuzzer,address,undefined)
# in build-fuzz/, replays the saved reproducers of tests/fuzz/regressions/<target>/, then fuzzes
# each target for FUZZ_SECONDS (default 60, as in CI; run longer by hand, e.g. FUZZ_SECONDS=3600)
# from the seed corpus tests/fuzz/corpus/<target>/ (new inputs go to build-fuzz/corpus/<target>/,
# crashes to build-fuzz/artifacts/<target>/). Prints the executions per target; exits 1 if any
# target crashed, leaked, timed out or ran out of memory, or a reproducer still fails.
#   FUZZ_TARGETS="http_fuzz codec_fuzz"   a subset        FUZZ_JOBS=2   build parallelism
#   FUZZ_NO_REGRESSIONS=1                 skip the replay of saved reproducers
#   FUZZ_UNIT_TESTS=1                     also build the unit tests in the same ASan+UBSan build
#                                         and run them (ctest -L unit) before fuzzing: CI's
#                                         sanitizer stage, one instrumented build for both
#   FUZZ_IGNORE_KNOWN=1                   (by hand, never in CI) let the known invalid-UTF-8 and
#                                         number-overflow exceptions through, to explore past them
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
BUILD=${FUZZ_BUILD_DIR:-build-fuzz}
TARGETS=${FUZZ_TARGETS:-run_request_fuzz sweep_fuzz http_fuzz ws_message_fuzz codec_fuzz documents_fuzz}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

UNIT=${FUZZ_UNIT_TESTS:-0}
tests_opt=OFF
[ "$UNIT" = 1 ] && tests_opt=ON

start=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DEELAB_BUILD_BENCH=OFF -DEELAB_BUILD_TESTS=$tests_opt -DEELAB_FUZZ=ON >/dev/null || exit 1
# shellcheck disable=SC2086
cmake --build "$BUILD" -j"${FUZZ_JOBS:-2}" --target $TARGETS || exit 1
[ "$UNIT" = 1 ] && { cmake --build "$BUILD" -j"${FUZZ_JOBS:-2}" || exit 1; }
echo "fuzz: built in $(( $(date +%s) - start )) s"

if [ "$UNIT" = 1 ]; then
  echo "== unit tests under -fsanitize=address,undefined (the fuzz build)"
  t0=$(date +%s)
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$BUILD" -L unit --output-on-failure -j2 || { echo "fuzz: the unit tests failed under ASan+UBSan"; exit 1; }
  echo "fuzz: unit tests in $(( $(date +%s) - t0 )) s"
fi

max_len_of() {
  case "$1" in
    http_fuzz) echo 16384 ;;
    codec_fuzz) echo 2048 ;;
    ws_message_fuzz) echo 4096 ;;
    documents_fuzz) echo 16384 ;;  # the paper's grids (data/paper_grids.json) are 5 kB
    *) echo 8192 ;;
  esac
}
# Worker and sweep threads of the http target allocate during an input: no per-input leak check.
asan_of() {
  case "$1" in
    http_fuzz) echo "detect_leaks=0:allocator_may_return_null=1" ;;
    *) echo "detect_leaks=1:allocator_may_return_null=1" ;;
  esac
}
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

failed=()
summary=()
for t in $TARGETS; do
  bin="$BUILD/tests/fuzz/$t"
  name=${t%_fuzz}
  seeds="tests/fuzz/corpus/$name"
  work="$BUILD/corpus/$name"
  art="$BUILD/artifacts/$name"
  mkdir -p "$work" "$art"
  regs=(tests/fuzz/regressions/"$name"/*)
  if [ "${FUZZ_NO_REGRESSIONS:-0}" != 1 ] && [ -e "${regs[0]}" ]; then
    echo "== $t: replaying ${#regs[@]} saved reproducer(s)"
    for r in "${regs[@]}"; do
      if ASAN_OPTIONS=$(asan_of "$t") "$bin" -rss_limit_mb=2048 -timeout=30 "$r" >"$art/replay-$(basename "$r").log" 2>&1; then
        echo "   ok    $r"
      else
        echo "   FAIL  $r ($(grep -m1 -E 'FUZZ FINDING|ERROR: |runtime error|terminate called|what\(\)' "$art/replay-$(basename "$r").log" | cut -c1-160))"
        failed+=("$t:regression:$(basename "$r")")
      fi
    done
  fi
  echo "== $t: fuzzing for ${SECONDS_PER_TARGET} s (max_len $(max_len_of "$t"))"
  log="$art/fuzz.log"
  rm -f "$art"/crash-* "$art"/leak-* "$art"/timeout-* "$art"/oom-*
  # Fork mode, going on after a crash: one run lists every distinct crash, not just the first.
  t0=$(date +%s)
  ASAN_OPTIONS=$(asan_of "$t") "$bin" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -max_total_time="$SECONDS_PER_TARGET" -max_len="$(max_len_of "$t")" \
    -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=30 -artifact_prefix="$art/" \
    "$work" "$seeds" >"$log" 2>&1
  last=$(grep -E '^#[0-9]+: cov' "$log" | tail -1)
  execs=$(echo "$last" | grep -o '^#[0-9]*' | tr -d '#')
  cov=$(echo "$last" | grep -o 'cov: [0-9]*')
  found=( $(ls "$art"/crash-* "$art"/leak-* "$art"/timeout-* "$art"/oom-* 2>/dev/null) )
  if [ ${#found[@]} -gt 0 ]; then
    echo "   ${#found[@]} crashing input(s) in ${execs:-?} executions, $(( $(date +%s) - t0 )) s; what each does (first 8):"
    for c in "${found[@]:0:8}"; do
      what=$(ASAN_OPTIONS=$(asan_of "$t") "$bin" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=30 "$c" 2>&1 |
        grep -m1 -E 'FUZZ FINDING|what\(\)|ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error|ERROR: libFuzzer' | cut -c1-200)
      echo "   $(basename "$c"): $what"
    done
    failed+=("$t")
    summary+=("$(printf '%-18s %12s execs  %-10s %d crashing input(s) in %s' "$t" "${execs:-?}" "$cov" ${#found[@]} "$art")")
  else
    echo "   ok: ${execs:-?} executions, $cov, corpus $(ls "$work" | wc -l) files"
    summary+=("$(printf '%-18s %12s execs  %-10s ok' "$t" "${execs:-?}" "$cov")")
  fi
done

echo "== fuzz summary (${SECONDS_PER_TARGET} s per target, $(( $(date +%s) - start )) s in all)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: no crash"
