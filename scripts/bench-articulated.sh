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
# Environment: ROUNDS (default 8), REPS (default 3), BENCH_MIN_TIME (default 0.05 s per
# repetition), BUILD_DIR (default build-bench). JSON: $BUILD_DIR/bench-results/articulated/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
rounds="${ROUNDS:-8}"
reps="${REPS:-3}"
min_time="${BENCH_MIN_TIME:-0.05}"
do_build=1
measure=1
for arg in "$@"; do
  case "$arg" in
    --no-build) do_build=0 ;;
    --report) do_build=0; measure=0 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "unknown argument: $arg" >&2; exit 2 ;;
  esac
done

if [[ $do_build == 1 ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DEELAB_BUILD_BENCH=ON -DEELAB_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j2 --target eelab_bench_rhs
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
