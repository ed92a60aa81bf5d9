#!/usr/bin/env bash
# Load test of `eelab serve` (loopback only; every measurement bounded in time or count).
# Prints Markdown for docs/benchmarks-server.md, each figure the median of REPEAT runs:
#   GET /api/v1/runs/{id}        one run, with its documents (target: >= 20 000 req/s, p99 < 5 ms)
#   GET /api/v1/runs?limit=50    a page of 50 summaries
#   POST /api/v1/runs            tiny runs (bound by the store's commits) and small runs (bound by
#                                simulation: compared with `eelab simulate` time x workers)
# on a store seeded with RUNS runs by eelab_db_seed. Settings (environment): BUILD_DIR (build),
# RUNS (5000), DURATION (10s), REPEAT (3), CONNS (32), THREADS (wrk threads, 1), WORKERS (2),
# IO_THREADS (2), POST_TINY (2000), POST_SMALL (60).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build}"
bin="$build_dir/eelab"
seed="$build_dir/eelab_db_seed"
runs="${RUNS:-5000}"
duration="${DURATION:-10s}"
repeat="${REPEAT:-3}"
conns="${CONNS:-32}"
threads="${THREADS:-1}"
workers="${WORKERS:-2}"
io_threads="${IO_THREADS:-2}"
post_tiny="${POST_TINY:-2000}"
post_small="${POST_SMALL:-60}"
tiny='{"robot":"rov","stop":{"distance_m":0.01},"output":{"rate_hz":0}}'
small='{"robot":"snake","stop":{"distance_m":10}}'

for t in wrk node; do
  command -v "$t" >/dev/null || { echo "load-server: $t is missing (scripts/install-deps.sh installs wrk)" >&2; exit 1; }
done
for f in "$bin" "$seed"; do
  [ -x "$f" ] || { echo "load-server: $f is missing: cmake --build $build_dir --target eelab eelab_db_seed" >&2; exit 1; }
done

tmp="$(mktemp -d)"
spid=""
cleanup() {
  if [ -n "$spid" ] && kill -0 "$spid" 2>/dev/null; then kill -TERM "$spid"; wait "$spid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
tck="$(getconf CLK_TCK)"

start_server() { # DB [extra serve options...]; sets spid and base
  local db="$1"
  shift
  "$bin" serve --host 127.0.0.1 --port 0 --db "$db" --workers "$workers" --io-threads "$io_threads" "$@" \
    >"$tmp/serve.out" 2>"$tmp/serve.err" &
  spid=$!
  local port=""
  for _ in $(seq 200); do
    port="$(sed -n 's/.*listening on http:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/serve.out")"
    [ -n "$port" ] && break
    sleep 0.05
  done
  [ -n "$port" ] || { echo "load-server: the server did not start" >&2; cat "$tmp/serve.err" >&2; exit 1; }
  base="http://127.0.0.1:$port"
}
stop_server() {
  kill -TERM "$spid"
  wait "$spid" || { echo "load-server: the server exited with $?" >&2; exit 1; }
  spid=""
}
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
to_ms() { # wrk latency text (850.00us, 3.36ms, 1.02s) -> ms
  awk -v x="$1" 'BEGIN { u = x; sub(/[0-9.]+/, "", u); v = x + 0;
    if (u == "us") v /= 1000; else if (u == "s") v *= 1000; else if (u == "m") v *= 60000; printf "%.3f", v }'
}

# One wrk measurement, REPEAT times: prints a table row of medians: req/s, p50, p99, server and
# client (wrk) CPU per request, the request rate an idle machine could serve (cores / CPU per
# request, server + client), non-2xx count. The CPU figures do not depend on what else runs.
measure() {
  local label="$1" url="$2"
  : >"$tmp/m"
  for _ in $(seq "$repeat"); do
    local c0 c1 out
    c0="$(cpu_ticks "$spid")"
    out="$(/usr/bin/time -f 'WRKCPU %U %S' wrk -t"$threads" -c"$conns" -d"$duration" --latency "$url" 2>&1)"
    c1="$(cpu_ticks "$spid")"
    local rps p50 p99 total bad
    rps="$(awk '/^Requests\/sec:/ {print $2}' <<<"$out")"
    p50="$(to_ms "$(awk '$1 == "50%" {print $2}' <<<"$out")")"
    p99="$(to_ms "$(awk '$1 == "99%" {print $2}' <<<"$out")")"
    total="$(awk '/requests in/ {print $1}' <<<"$out")"
    bad="$(awk '/Non-2xx/ {print $5}' <<<"$out")"
    local server_us client_us
    server_us="$(awk -v c=$((c1 - c0)) -v t="$tck" -v n="$total" 'BEGIN {printf "%.1f", c / t / n * 1e6}')"
    client_us="$(awk -v n="$total" '$1 == "WRKCPU" {printf "%.1f", ($2 + $3) / n * 1e6}' <<<"$out")"
    echo "$rps $p50 $p99 $server_us $client_us $(awk -v a="$server_us" -v b="$client_us" -v c="$(nproc)" 'BEGIN {printf "%.0f", c * 1e6 / (a + b)}') ${bad:-0}" >>"$tmp/m"
  done
  local cols=()
  for k in 1 2 3 4 5 6; do cols+=("$(awk -v k=$k '{print $k}' "$tmp/m" | median)"); done
  local bad_total
  bad_total="$(awk '{s += $7} END {print s}' "$tmp/m")"
  printf '| %s | %.0f | %.2f | %.2f | %.0f | %.0f | %.0f | %s |\n' "$label" "${cols[0]}" "${cols[1]}" "${cols[2]}" "${cols[3]}" "${cols[4]}" "${cols[5]}" "$bad_total"
}

echo "## eelab serve under load"
echo
echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo); load average before: $(cut -d' ' -f1-3 /proc/loadavg)."
echo "Server: \`eelab serve --workers $workers --io-threads $io_threads\` (Release), store seeded with $runs runs by"
echo "\`eelab_db_seed --runs $runs --durability normal\`; client: \`wrk -t$threads -c$conns -d$duration --latency URL\`,"
echo "medians of $repeat runs; server CPU from /proc (utime + stime) over each run."
echo

"$seed" --runs "$runs" --db "$tmp/load.db" --skip-layout --keep --repeat 1 --durability normal >/dev/null
start_server "$tmp/load.db"
id="$(node -e '
  fetch(process.argv[1] + "/api/v1/runs?status=completed&limit=1").then(r => r.json())
    .then(p => console.log(p.items[0].id))' "$base")"
bytes_run="$(node -e 'fetch(process.argv[1]).then(r => r.text()).then(t => console.log(Buffer.byteLength(t)))' "$base/api/v1/runs/$id")"
bytes_list="$(node -e 'fetch(process.argv[1]).then(r => r.text()).then(t => console.log(Buffer.byteLength(t)))' "$base/api/v1/runs?limit=50")"

echo "| request | req/s | p50 ms | p99 ms | server CPU µs/req | wrk CPU µs/req | idle-machine req/s (cores / CPU per req) | non-2xx |"
echo "|---|---|---|---|---|---|---|---|"
measure "GET /api/v1/runs/{id} ($bytes_run B)" "$base/api/v1/runs/$id"
measure "GET /api/v1/runs?limit=50 ($bytes_list B)" "$base/api/v1/runs?limit=50"
measure "GET /api/v1/health (no store, baseline)" "$base/api/v1/health"
stop_server
echo

# POST: a fresh store, a queue that never refuses.
echo "$small" >"$tmp/small.json"
cli_ms="$(for _ in $(seq 10); do
  s=$(date +%s%N); "$bin" simulate "$tmp/small.json" >/dev/null; e=$(date +%s%N); echo $(((e - s) / 1000)); done | median)"
cli_cpu_ms="$(for _ in $(seq 10); do
  /usr/bin/time -f '%U %S' "$bin" simulate "$tmp/small.json" 2>&1 >/dev/null | awk '{printf "%.1f\n", ($1 + $2) * 1000}'; done | median)"
echo "POST (\`node scripts/load-post.mjs BASE REQUEST COUNT CONCURRENCY\`; medians of $repeat; fresh store each time):"
echo
echo "| runs posted | accepted/s (201) | completed runs/s | server CPU ms/run | bound |"
echo "|---|---|---|---|---|"
for kind in tiny small; do
  : >"$tmp/p"
  for _ in $(seq "$repeat"); do
    rm -f "$tmp/post.db"*
    start_server "$tmp/post.db" --max-queued 1000000
    c0="$(cpu_ticks "$spid")"
    if [ "$kind" = tiny ]; then line="$(node scripts/load-post.mjs "$base" "$tiny" "$post_tiny" 16)"
    else line="$(node scripts/load-post.mjs "$base" "$small" "$post_small" 8)"; fi
    c1="$(cpu_ticks "$spid")"
    echo "$line" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const o=JSON.parse(s);
      o.cpu_ms_per_run=Number(process.argv[1])/Number(process.argv[2])*1000/o.accepted;console.log(JSON.stringify(o))})' \
      "$((c1 - c0))" "$tck" >>"$tmp/p"
    stop_server
  done
  acc="$(node -e 'const l=require("fs").readFileSync(process.argv[1],"utf8").trim().split("\n").map(JSON.parse);
    const m=a=>{a.sort((x,y)=>x-y);return a[Math.floor(a.length/2)]};
    console.log(m(l.map(x=>x.accept_per_s)).toFixed(0), m(l.map(x=>x.runs_per_s)).toFixed(1), m(l.map(x=>x.cpu_ms_per_run)).toFixed(2))' "$tmp/p")"
  read -r acc_s runs_s cpu_run <<<"$acc"
  if [ "$kind" = tiny ]; then
    echo "| $post_tiny tiny ROV runs (\`$tiny\`), 16 connections | $acc_s | $runs_s | $cpu_run | the store: 3 commits per run (create, start, finish) |"
  else
    bound="$(awk -v w="$workers" -v us="$cli_ms" 'BEGIN {printf "%.1f", w / (us / 1e6)}')"
    echo "| $post_small small snake runs (\`$small\`), 8 connections | $acc_s | $runs_s | $cpu_run | simulation: \`eelab simulate\` takes $(awk -v us="$cli_ms" 'BEGIN {printf "%.1f", us / 1000}') ms wall, $cli_cpu_ms ms CPU per run (median of 10, process start included): $workers workers / wall = $bound runs/s, $workers workers / CPU = $(awk -v w="$workers" -v ms="$cli_cpu_ms" 'BEGIN {printf "%.1f", w / (ms / 1000)}') runs/s |"
  fi
done
echo
echo "Load average after: $(cut -d' ' -f1-3 /proc/loadavg)."
