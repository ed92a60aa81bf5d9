#!/usr/bin/env bash
# ThreadSanitizer: builds the unit tests and eelab with clang-14 -fsanitize=thread in
# build-tsan/, runs the unit tests (ctest -L unit) and the server's integration tests
# (tests/stream, tests/sweeps, tests/hardening, tests/fuzz/raw_socket.test.mjs with a short budget) against the
# TSan eelab (EELAB_BIN). Every TSan report of every process goes to build-tsan/tsan-logs/; the
# script prints each report's first lines (the two stacks' tops) and exits 1 if there is any
# report or a test fails.  TSAN_JOBS=2: build parallelism.  TSAN_SKIP_NODE=1: unit tests only.
# TSAN_NODE_TESTS="tests/stream/": the Node test folders run against the TSan server.
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${TSAN_BUILD_DIR:-build-tsan}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
start=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DEELAB_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null || exit 1
cmake --build "$BUILD" -j"${TSAN_JOBS:-2}" || exit 1
built=$(date +%s)
echo "tsan: built in $(( built - start )) s"

logs="$PWD/$BUILD/tsan-logs"
rm -rf "$logs"
mkdir -p "$logs"
# log_path: one file per process (the servers the Node tests start write theirs there too).
export TSAN_OPTIONS="log_path=$logs/tsan halt_on_error=0 second_deadlock_stack=1 history_size=4 suppressions=$PWD/tests/tsan.supp"
rc=0
echo "== unit tests under TSan"
ctest --test-dir "$BUILD" -L unit --output-on-failure -j2 --timeout 600 || rc=1
unit_done=$(date +%s)
echo "tsan: unit tests in $(( unit_done - built )) s"
if [ "${TSAN_SKIP_NODE:-0}" != 1 ]; then
  echo "== server integration tests against the TSan eelab"
  # shellcheck disable=SC2086
  EELAB_BIN="$BUILD/eelab" node --test ${TSAN_NODE_TESTS:-tests/stream/ tests/sweeps/ tests/hardening/} || rc=1
  EELAB_BIN="$BUILD/eelab" RAW_FUZZ_CASES=${TSAN_RAW_CASES:-200} RAW_FUZZ_SECONDS=${TSAN_RAW_SECONDS:-60} \
    node --test tests/fuzz/raw_socket.test.mjs || rc=1
  echo "tsan: integration tests in $(( $(date +%s) - unit_done )) s"
fi

reports=$(cat "$logs"/tsan* 2>/dev/null | grep -c 'WARNING: ThreadSanitizer')
if [ "$reports" -gt 0 ]; then
  echo "== $reports ThreadSanitizer report(s) in $logs (first lines of each, deduplicated by location):"
  for f in "$logs"/tsan*; do
    awk '/WARNING: ThreadSanitizer/{n=1; print "--- " FILENAME} n&&n<=40{ if ($0 ~ /WARNING|#0 |#1 |#2 |Previous|Location|Mutex|SUMMARY/) print; n++ } /SUMMARY/{n=0}' "$f"
  done | head -400
  grep -h 'SUMMARY: ThreadSanitizer' "$logs"/tsan* | sort | uniq -c | sort -rn
  rc=1
else
  echo "tsan: no ThreadSanitizer report"
fi
echo "tsan: done in $(( $(date +%s) - start )) s (exit $rc)"
exit $rc
