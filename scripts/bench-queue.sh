#!/usr/bin/env bash
# The shared queue's cost and scaling (issue 15): a throwaway PostgreSQL (scripts/pg-harness.sh),
# a front end (`eelab serve --workers 0`) on loopback, N runs POSTed, then K `eelab worker`
# processes (--jobs 1 each, --exit-when-idle) drain the queue; prints the drain time and runs/s
# for each K, and the per-run overhead of claim + store (tiny runs, whose simulation is
# negligible, against `eelab simulate` of the same request in one process).
#   scripts/bench-queue.sh            (environment: RUNS_TINY 400, RUNS_SMALL 60, WORKERS "1 2 4")
# Loopback only; every wait is bounded. The harness runs PostgreSQL with fsync off, so commit
# costs are those of a database with a battery-backed or fast disk, not a slow one.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${EELAB_BIN:-build/eelab}"
runs_tiny="${RUNS_TINY:-400}" runs_small="${RUNS_SMALL:-60}" workers_list="${WORKERS:-1 2 4}"
tiny='{"robot":"rov","stop":{"distance_m":0.01},"output":{"rate_hz":0}}'
small='{"robot":"snake","snake":{"links":5},"stop":{"distance_m":1},"output":{"rate_hz":0}}'
scripts/pg-harness.sh start >/dev/null
tmp="$(mktemp -d)" spid=""
cleanup() { [ -n "$spid" ] && kill "$spid" 2>/dev/null; rm -rf "$tmp"; scripts/pg-harness.sh dropdb eelab_bench_queue >/dev/null 2>&1 || true; }
trap cleanup EXIT

now() { date +%s.%N; }
calc() { awk "BEGIN { print $* }"; }
hz=$(getconf CLK_TCK)
cpu_of() { local sum=0 p; for p in "$@"; do [ -r "/proc/$p/stat" ] && sum=$(( sum + $(awk '{print $14 + $15}' "/proc/$p/stat") )); done; echo "$sum"; }
pg_cpu() { cpu_of $(pgrep -u postgres -d ' ' postgres || true); }
post_runs() {  # post_runs N BODY: N runs through the front end, 8 at a time
  node -e '
    const [base, n, body] = process.argv.slice(1);
    let left = Number(n), failed = 0;
    async function one() { while (left-- > 0) { const r = await fetch(base + "/api/v1/runs", {method: "POST",
      headers: {"content-type": "application/json"}, body}); if (r.status !== 201) failed++; await r.arrayBuffer(); } }
    Promise.all(Array.from({length: 8}, one)).then(() => { if (failed) { console.error(failed + " POSTs failed"); process.exit(1); } });
  ' "$base" "$1" "$2"
}
queued() { curl -sf "$base/api/v1/runs?status=queued&limit=1" | sed -E 's/.*"total":([0-9]+).*/\1/'; }

for kind in tiny small; do
  body=$tiny n=$runs_tiny; [ "$kind" = small ] && body=$small n=$runs_small
  # The in-process cost of one such run: 100 of them in one `eelab sweep --jobs 1` (a second axis
  # value that changes nothing: stop.max_time_s), less one process start.
  t0=$(now); echo "$body" | "$bin" sweep - stop.max_time_s=1000:1099:1 --jobs 1 --quiet >/dev/null; t1=$(now)
  t2=$(now); "$bin" --version >/dev/null; t3=$(now)
  sim_ms=$(calc "($t1 - $t0 - ($t3 - $t2)) * 1000 / 100")
  for k in $workers_list; do
    url=$(scripts/pg-harness.sh createdb eelab_bench_queue)
    "$bin" serve --db "$url" --workers 0 --port 0 >"$tmp/serve.out" 2>"$tmp/serve.err" &
    spid=$!
    for _ in $(seq 100); do grep -q "listening on" "$tmp/serve.out" 2>/dev/null && break; sleep 0.1; done
    base=$(sed -nE 's/.*listening on (http:\/\/[0-9.:]+).*/\1/p' "$tmp/serve.out" | head -1)
    post_runs "$n" "$body"
    [ "$(queued)" = "$n" ] || { echo "bench-queue: expected $n queued runs, the store says $(queued)" >&2; exit 1; }
    pg0=$(pg_cpu)
    t0=$(now)
    pids=()
    for _ in $(seq "$k"); do timeout 600 "$bin" worker --db "$url" --jobs 1 --exit-when-idle 1 --poll-ms 20 >/dev/null 2>&1 & pids+=($!); done
    # Drained: no run queued or running (the workers' idle second is not counted).
    for _ in $(seq 6000); do
      [ "$(curl -sf "$base/api/v1/runs?status=completed&limit=1" | sed -E 's/.*"total":([0-9]+).*/\1/')" = "$n" ] && break
      sleep 0.05
    done
    t1=$(now)
    # (the workers idle for a second before they exit; each runs under `timeout`, its parent)
    wcpu=$(cpu_of $(for p in "${pids[@]}"; do pgrep -P "$p"; done)) pg1=$(pg_cpu)
    wait "${pids[@]}" || true
    kill "$spid"; wait "$spid" 2>/dev/null || true; spid=""
    scripts/pg-harness.sh dropdb eelab_bench_queue >/dev/null
    dt=$(calc "$t1 - $t0")
    printf '%s runs x %d, %d worker(s): %.2f s, %.1f runs/s; CPU per run: worker %.2f ms, PostgreSQL %.2f ms (the simulation alone %.2f ms); load %s\n' \
      "$kind" "$n" "$k" "$dt" "$(calc "$n / $dt")" "$(calc "$wcpu * 1000 / $hz / $n")" "$(calc "($pg1 - $pg0) * 1000 / $hz / $n")" \
      "$sim_ms" "$(cut -d' ' -f1 /proc/loadavg)"
  done
done
