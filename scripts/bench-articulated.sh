#!/usr/bin/env bash
# Issue 14 goal 3: RHS time against n (2..200) of the closed form (BM_RhsClosedForm) and the
# articulated-body recursion (BM_RhsArticulated), measured as an interleaved A/B: ROUNDS rounds,
# each running both benchmark families (the order swapped every round) with REPS repetitions;
# then the medians over all repetitions, the crossover, the table of docs/benchmarks.md and the
# log-log plot (scripts/plot-articulated.py -> docs/figures/articulated-rhs-vs-n.{svg,png}).
#
#   scripts/bench-articulated.sh             build build-bench/ (Release) and measure
#   scripts/bench-articulated.sh --no-build  use the binaries already built
#   scripts/bench-articulated.sh --report    only re-print the table and re-draw the plot
#
#   OLD_BUILD_DIR=dir scripts/bench-articulated.sh --ab
#                                            the production A/B instead: SnakeSystem::rhs
#                                            (BM_SnakeRhs) and the n = 10 run at bdf 1e-8
#                                            (BM_SnakeRun) of the binaries in dir (the code before
#                                            the switch, e.g. commit 0b2bc54 built there) against
#                                            $BUILD_DIR's, alternated for ROUNDS rounds
#
# Environment: ROUNDS (default 8), REPS (default 3), BENCH_MIN_TIME (default 0.05 s per
# repetition), BUILD_DIR (default build-bench). JSON: $BUILD_DIR/bench-results/articulated/
# (and .../articulated-ab/).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
rounds="${ROUNDS:-8}"
reps="${REPS:-3}"
min_time="${BENCH_MIN_TIME:-0.05}"
do_build=1
measure=1
ab=0
for arg in "$@"; do
  case "$arg" in
    --ab) ab=1; do_build=0 ;;
    --no-build) do_build=0 ;;
    --report) do_build=0; measure=0 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "unknown argument: $arg" >&2; exit 2 ;;
  esac
done

if [[ $do_build == 1 ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DEELAB_BUILD_BENCH=ON -DEELAB_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j2 --target eelab_bench_rhs
fi

if [[ $ab == 1 ]]; then
  old="${OLD_BUILD_DIR:?OLD_BUILD_DIR: the build directory of the code before}"
  out="$build/bench-results/articulated-ab"
  rm -rf "$out"
  mkdir -p "$out"
  echo "start: $(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg)"
  for ((r = 1; r <= rounds; r++)); do
    if (( r % 2 )); then order=(old new); else order=(new old); fi
    for v in "${order[@]}"; do
      d="$build"; [[ $v == old ]] && d="$old"
      "$d/bench/eelab_bench_rhs" --benchmark_filter='^BM_SnakeRhs/' --benchmark_repetitions="$reps" \
        --benchmark_min_time=0.1 --benchmark_out="$out/rhs-$v-$r.json" --benchmark_out_format=json >/dev/null 2>&1
      "$d/bench/eelab_bench_run" --benchmark_filter='^BM_SnakeRun/bdf/tol:1e-08/rate:0' \
        --benchmark_repetitions="$reps" --benchmark_out="$out/run-$v-$r.json" --benchmark_out_format=json >/dev/null 2>&1
    done
    echo "round $r/$rounds done, load $(cut -d' ' -f1-3 /proc/loadavg)"
  done
  echo "end: $(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg)"
  /usr/bin/python3 - "$out" <<'PY'
import glob, json, os, statistics, sys
cpu, wall, counters = {}, {}, {}
for path in sorted(glob.glob(os.path.join(sys.argv[1], "*.json"))):
    v = os.path.basename(path).split("-")[1]
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        s = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        k = (b["run_name"], v)
        cpu.setdefault(k, []).append(b["cpu_time"] * s)
        wall.setdefault(k, []).append(b["real_time"] * s)
        for c in ("steps", "rhs_evals", "energy_j", "t_end_s"):
            if c in b:
                counters.setdefault(k, {})[c] = b[c]
f = lambda t: f"{t * 1e6:.3g} µs" if t < 1e-3 else f"{t * 1e3:.3g} ms"
print("| benchmark | before (closed form) | after | × | samples |")
print("|---|---|---|---|---|")
for name in sorted({k[0] for k in cpu}, key=lambda n: (n.split("/")[0], int(n.split("/")[1]) if n.split("/")[1].isdigit() else 0)):
    o, n = statistics.median(cpu[(name, "old")]), statistics.median(cpu[(name, "new")])
    ow, nw = statistics.median(wall[(name, "old")]), statistics.median(wall[(name, "new")])
    print(f"| {name} | {f(o)} ({f(ow)}) | {f(n)} ({f(nw)}) | {o / n:.2f}× | {len(cpu[(name, 'old')])} + {len(cpu[(name, 'new')])} |")
for name in sorted({k[0] for k in counters}):
    print(name, "old", counters[(name, "old")], "new", counters[(name, "new")])
PY
  exit 0
fi

out="$build/bench-results/articulated"
if [[ $measure == 1 ]]; then
  rm -rf "$out"
  mkdir -p "$out"
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), load: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "start: $(date -u +%FT%TZ)"
  for ((r = 1; r <= rounds; r++)); do
    if (( r % 2 )); then order=(ClosedForm Articulated); else order=(Articulated ClosedForm); fi
    for f in "${order[@]}"; do
      "$build/bench/eelab_bench_rhs" --benchmark_filter="^BM_Rhs$f/" --benchmark_repetitions="$reps" \
        --benchmark_min_time="$min_time" --benchmark_out="$out/round$r-$f.json" --benchmark_out_format=json >/dev/null
    done
    echo "round $r/$rounds done, load $(cut -d' ' -f1-3 /proc/loadavg)"
  done
  echo "end: $(date -u +%FT%TZ), load: $(cut -d' ' -f1-3 /proc/loadavg)"
fi

/usr/bin/python3 "$root/scripts/plot-articulated.py" "$out" "$root/docs/figures/articulated-rhs-vs-n"
