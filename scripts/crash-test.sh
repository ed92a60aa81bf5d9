#!/usr/bin/env bash
# Crash test of `eelab serve` (issue 11, item 9): kill -9 at random moments under load, restart,
# check that nothing the server acknowledged is lost (scripts/crash-test.mjs says what is checked).
#   scripts/crash-test.sh            50 cycles, at most 300 s (CI)
#   CRASH_CYCLES=500 CRASH_BUDGET_S=3600 scripts/crash-test.sh      longer
#   CRASH_SEED=<n> scripts/crash-test.sh                            replays a schedule
# Builds eelab into ${BUILD_DIR:-build} when needed. Loopback only; temporary files are removed
# (kept, and named, when a check fails).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build}"
for tool in node sqlite3 cmake; do
  command -v "$tool" >/dev/null || { echo "crash-test: $tool is missing (scripts/install-deps.sh)" >&2; exit 1; }
done
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DEELAB_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build_dir" -j"${JOBS:-2}" --target eelab
export EELAB_BIN="$PWD/$build_dir/eelab"
# The driver bounds itself (CRASH_BUDGET_S); this bounds a hung driver.
timeout "$(( ${CRASH_BUDGET_S:-300} + 120 ))" node scripts/crash-test.mjs
