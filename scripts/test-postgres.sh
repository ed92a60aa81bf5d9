#!/usr/bin/env bash
# The tests against the PostgreSQL backend (issue 15), on a throwaway PostgreSQL 15 of its own
# (scripts/pg-harness.sh, under $EELAB_PG_DIR, stopped and removed at the end, also on failure):
#   store    tests/db/store_contract_test.cpp with EELAB_TEST_PG_URL set: every case on SQLite and
#            on a fresh PostgreSQL database (none may be skipped);
#   rest     scripts/test-integration.sh with EELAB_TEST_PG_URL set: the REST contract suite
#            (Spectral, Prism, the fuzzers) against `eelab serve --db postgresql://...`, one fresh
#            database per server (tests/integration/lib/procs.mjs);
#   node     node --test tests/stream/ tests/sweeps/ tests/hardening/ the same way.
# Tests that need a SQLite file are skipped there, each with its reason (skipOnPostgres in
# procs.mjs): the 10 000-run walk and the 30 000-run export seeded with eelab_db_seed;
# tests/faults/ (faults of the SQLite file) is not run.
# PG_PARTS="store rest node" (the default) picks the parts; every chosen part runs, and the exit
# status is non-zero when any failed. BUILD_DIR (default build), JOBS (default 2).
set -uo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build}"
parts="${PG_PARTS:-store rest node}"
export EELAB_PG_DIR="${EELAB_PG_DIR:-/tmp/eelab-pgt-$$}"

trap 'scripts/pg-harness.sh stop' EXIT
trap 'exit 130' INT TERM
url="$(scripts/pg-harness.sh start)" || exit 1
export EELAB_TEST_PG_URL="$url"
echo "test-postgres: PostgreSQL at $url (files in $EELAB_PG_DIR)"

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DEELAB_BUILD_BENCH=OFF >/dev/null || exit 1
fi
cmake --build "$build_dir" -j"${JOBS:-2}" --target db_store_contract_test eelab eelab_db_seed || exit 1
export EELAB_BIN="$PWD/$build_dir/eelab"

failed=()
run_part() {  # run_part NAME COMMAND...
  local name="$1" t0 rc
  shift
  echo "== test-postgres: $name"
  t0=$(date +%s)
  "$@"
  rc=$?
  echo "== test-postgres: $name: exit $rc in $(( $(date +%s) - t0 )) s"
  [ "$rc" = 0 ] || failed+=("$name")
}

store_part() {
  local out="$EELAB_PG_DIR/store_contract.log"
  timeout 900 "$build_dir/tests/db/db_store_contract_test" 2>&1 | tee "$out"
  local rc=${PIPESTATUS[0]}
  # With the server given, nothing may be skipped: a skip would mean the PostgreSQL half did not run.
  if grep -q '^\[  SKIPPED \]' "$out"; then
    echo "test-postgres: store contract cases were skipped although EELAB_TEST_PG_URL is set" >&2
    return 1
  fi
  return "$rc"
}

for part in $parts; do
  case "$part" in
    store) run_part "store contract (SQLite and PostgreSQL)" store_part ;;
    rest) run_part "REST contract and integration suites on PostgreSQL" scripts/test-integration.sh ;;
    node) run_part "stream, sweep, hardening, metrics and worker suites on PostgreSQL" \
            timeout "${EELAB_PG_NODE_TIMEOUT:-1800}" node --test --test-concurrency=1 tests/stream/ tests/sweeps/ tests/hardening/ \
            tests/metrics/ tests/worker/ ;;
    *) echo "test-postgres: unknown part '$part' (store, rest, node)" >&2; failed+=("$part") ;;
  esac
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "test-postgres: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "test-postgres: every part passed ($parts)"
