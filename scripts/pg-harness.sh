#!/usr/bin/env bash
# A throwaway PostgreSQL 15 cluster for the tests (scripts/test-postgres.sh, the PostgreSQL
# instantiation of tests/db/store_contract_test.cpp, the Node suites with EELAB_TEST_PG_URL).
#
#   scripts/pg-harness.sh start          start it (a no-op when it runs); prints the URL
#   scripts/pg-harness.sh url            prints postgresql://postgres@127.0.0.1:PORT/postgres (exit 1: not running)
#   scripts/pg-harness.sh createdb NAME  a fresh, empty database NAME (dropped first if it exists); prints its URL
#   scripts/pg-harness.sh dropdb NAME    drops NAME (with FORCE: its sessions are ended)
#   scripts/pg-harness.sh psql [ARG...]  psql on the postgres database (e.g. -c 'SELECT 1')
#   scripts/pg-harness.sh status         "running URL" or "stopped" (exit 0 / 3)
#   scripts/pg-harness.sh stop           stops it and removes every file of it (a no-op when stopped)
#
# Everything lives in ${EELAB_PG_DIR:-/tmp/eelab-pg-<uid>}: data/ (initdb -A trust -E UTF8
# --locale=C.UTF-8 --no-sync), s/ (the unix socket; a short path), log, port. The server listens
# on 127.0.0.1 only, on a free port (EELAB_PG_PORT to choose one), with fsync, synchronous_commit
# and full_page_writes off: the data is disposable. As root, initdb and pg_ctl run as the postgres
# user (initdb refuses root). Every wait is bounded (pg_ctl -t, timeout on psql).
# PostgreSQL 15's binaries come from Debian's postgresql package (scripts/install-deps.sh).
set -euo pipefail

pg_bin="${EELAB_PG_BIN:-/usr/lib/postgresql/15/bin}"
state="${EELAB_PG_DIR:-/tmp/eelab-pg-$(id -u)}"
data="$state/data"
sock="$state/s"
log="$state/log"

die() { echo "pg-harness: $*" >&2; exit 1; }

[ -x "$pg_bin/pg_ctl" ] || die "$pg_bin/pg_ctl is missing: install Debian's postgresql (scripts/install-deps.sh), or set EELAB_PG_BIN"

# initdb and pg_ctl refuse to run as root: run them as postgres then, from / (runuser warns when
# it cannot enter the current directory).
as_owner() {
  if [ "$(id -u)" = 0 ]; then
    (cd / && runuser -u postgres -- "$@")
  else
    "$@"
  fi
}

port_of() { cat "$state/port" 2>/dev/null || true; }
url_of() { echo "postgresql://postgres@127.0.0.1:$1/${2:-postgres}"; }

running() {
  local port
  port="$(port_of)"
  [ -n "$port" ] && [ -f "$data/postmaster.pid" ] || return 1
  as_owner "$pg_bin/pg_ctl" -D "$data" status >/dev/null 2>&1 || return 1
  timeout 10 "$pg_bin/pg_isready" -q -h 127.0.0.1 -p "$port" -t 5 >/dev/null 2>&1
}

run_psql() {
  local port
  port="$(port_of)"
  PGOPTIONS="-c client_min_messages=warning" PGCONNECT_TIMEOUT=5 timeout 60 "$pg_bin/psql" -X -q -v ON_ERROR_STOP=1 -h 127.0.0.1 -p "$port" -U postgres -d postgres "$@"
}

port_free() {  # nothing listens on 127.0.0.1:$1
  ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

check_name() {
  [[ "$1" =~ ^[a-z_][a-z0-9_]{0,62}$ ]] || die "database name '$1' must match [a-z_][a-z0-9_]{0,62}"
}

start() {
  if running; then
    url_of "$(port_of)"
    return 0
  fi
  # Left over from a cluster that died: stop what may still run of it, start afresh.
  if [ -d "$state" ]; then
    [ -f "$data/postmaster.pid" ] && as_owner "$pg_bin/pg_ctl" -D "$data" -m immediate -w -t 20 stop >/dev/null 2>&1 || true
    rm -rf "$state"
  fi
  mkdir -p "$state" "$sock"
  chmod 755 "$state"
  chmod 1777 "$sock" 2>/dev/null || chmod 755 "$sock"
  if [ "$(id -u)" = 0 ]; then chown postgres:postgres "$state" "$sock"; fi
  as_owner "$pg_bin/initdb" -D "$data" -U postgres -A trust -E UTF8 --locale=C.UTF-8 --no-sync >"$state/initdb.log" 2>&1 ||
    die "initdb failed: $(tail -n 5 "$state/initdb.log")"
  local attempt port
  for attempt in 1 2 3 4 5 6 7 8; do
    if [ -n "${EELAB_PG_PORT:-}" ]; then
      port="$EELAB_PG_PORT"
    else
      port=$((20000 + (RANDOM * 32768 + RANDOM) % 30000))
      port_free "$port" || continue
    fi
    echo "$port" >"$state/port"
    if as_owner "$pg_bin/pg_ctl" -D "$data" -l "$log" -w -t 60 \
         -o "-p $port -k $sock -c listen_addresses=127.0.0.1 -c fsync=off -c synchronous_commit=off -c full_page_writes=off -c max_connections=200" \
         start >/dev/null 2>&1; then
      url_of "$port"
      return 0
    fi
    [ -n "${EELAB_PG_PORT:-}" ] && break
  done
  local why
  why="$(tail -n 5 "$log" 2>/dev/null || true)"
  stop >/dev/null 2>&1 || true
  die "the server did not start (attempt $attempt): $why"
}

stop() {
  [ -d "$state" ] || return 0
  if [ -f "$data/postmaster.pid" ]; then
    if ! as_owner "$pg_bin/pg_ctl" -D "$data" -m fast -w -t 30 stop >/dev/null 2>&1; then
      as_owner "$pg_bin/pg_ctl" -D "$data" -m immediate -w -t 20 stop >/dev/null 2>&1 || true
    fi
  fi
  # Our postmaster only (its pid file), should pg_ctl have given up.
  if [ -f "$data/postmaster.pid" ]; then
    local pid
    pid="$(head -n 1 "$data/postmaster.pid")"
    if [[ "$pid" =~ ^[0-9]+$ ]] && [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q "$data"; then
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  rm -rf "$state"
}

cmd="${1:-}"
shift || true
case "$cmd" in
  start) start ;;
  stop) stop ;;
  url)
    running || die "not running (scripts/pg-harness.sh start)"
    url_of "$(port_of)"
    ;;
  status)
    if running; then echo "running $(url_of "$(port_of)")"; else echo stopped; exit 3; fi
    ;;
  createdb)
    [ $# = 1 ] || die "usage: createdb NAME"
    check_name "$1"
    running || die "not running (scripts/pg-harness.sh start)"
    run_psql -c "DROP DATABASE IF EXISTS \"$1\" WITH (FORCE)" -c "CREATE DATABASE \"$1\"" >/dev/null
    url_of "$(port_of)" "$1"
    ;;
  dropdb)
    [ $# = 1 ] || die "usage: dropdb NAME"
    check_name "$1"
    running || die "not running (scripts/pg-harness.sh start)"
    run_psql -c "DROP DATABASE IF EXISTS \"$1\" WITH (FORCE)" >/dev/null
    ;;
  psql)
    running || die "not running (scripts/pg-harness.sh start)"
    run_psql "$@"
    ;;
  *) die "usage: $0 start|stop|url|status|createdb NAME|dropdb NAME|psql [ARG...]" ;;
esac
