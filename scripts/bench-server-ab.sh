#!/usr/bin/env bash
# A/B of one GET endpoint of `eelab serve` (issue 14 goal 5): two server binaries alternated,
# ROUNDS rounds, each a fresh copy of one seeded store, `wrk -t1 -c32 -d5s` on loopback; prints
# req/s and the server's CPU per request (utime + stime from /proc/PID/stat: less sensitive than
# req/s to the other tenants of a shared machine), then the medians.
#   scripts/bench-server-ab.sh OLD_BINARY NEW_BINARY
# Environment: URL (/api/v1/runs?limit=50), ROUNDS (4), RUNS (5000 seeded runs), SEED_BIN
# (build/eelab_db_seed), PORT (18556). In URL, {id} stands for the newest seeded run's id.
set -euo pipefail
old="$1" new="$2"
url="${URL:-/api/v1/runs?limit=50}" rounds="${ROUNDS:-4}" runs="${RUNS:-5000}" port="${PORT:-18556}"
seed_bin="${SEED_BIN:-build/eelab_db_seed}"
for t in wrk curl; do command -v "$t" >/dev/null || { echo "bench-server-ab: $t is missing" >&2; exit 1; }; done
tmp="$(mktemp -d)"
pid=""
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
"$seed_bin" --runs "$runs" --db "$tmp/seed.db" --durability normal --keep --skip-layout >/dev/null
results="$tmp/results"
for r in $(seq "$rounds"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    cp "$tmp/seed.db" "$tmp/run.db"; rm -f "$tmp/run.db-wal" "$tmp/run.db-shm"
    "$bin" serve --db "$tmp/run.db" --port "$port" --workers 1 >"$tmp/server.log" 2>&1 &
    pid=$!
    for _ in $(seq 100); do curl -sf -o /dev/null "http://127.0.0.1:$port/api/v1/health" && break; sleep 0.1; done
    if [[ "$url" == *"{id}"* ]]; then
      id=$(curl -sf "http://127.0.0.1:$port/api/v1/runs?limit=1" | sed -E 's/.*"id":"([^"]+)".*/\1/')
      url="${url//\{id\}/$id}"
    fi
    t0=$(awk '{print $14 + $15}' "/proc/$pid/stat")
    out=$(wrk -t1 -c32 -d5s "http://127.0.0.1:$port$url")
    t1=$(awk '{print $14 + $15}' "/proc/$pid/stat")
    kill "$pid"; wait "$pid" 2>/dev/null || true; pid=""
    n=$(echo "$out" | awk '/requests in/ {print $1}')
    rps=$(echo "$out" | awk '/Requests\/sec/ {print $2}')
    us=$(( (t1 - t0) * 1000000 / $(getconf CLK_TCK) / n ))
    echo "$r $which req/s $rps server_cpu_us/req $us load $(cut -d' ' -f1 /proc/loadavg)" | tee -a "$results"
  done
done
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
for which in old new; do
  echo "$which: median req/s $(awk -v w="$which" '$2 == w {print $4}' "$results" | median)," \
    "median server CPU $(awk -v w="$which" '$2 == w {print $6}' "$results" | median) us/req"
done
