#!/usr/bin/env bash
# Issue 14 goals 1 and 4 with solver.method radau (docs/benchmarks.md, "goal 1: radau"):
#
#   scripts/bench-radau.sh NEW_EELAB [OLD_EELAB]
#
# 1. The issue's snake case (4 m, lateral α 30°, ω 120°/s, δ 40°, rtol = atol = 1e-8, output off)
#    for n = 5, 10, 20, per run in one process: (CPU of a 40-run `eelab sweep --jobs 1` − CPU of a
#    1-run one) / 39, NEW with radau against OLD with bdf (OLD defaults to NEW), the two commands
#    alternated by farm-bench (FARM_RUNS pairs, default 10; medians).
# 2. Each method's steps, evaluations, Jacobians and |E − E(bdf 1e-10)| / E (deterministic).
# 3. `eelab paper` (479 runs): NEW against OLD at --jobs 2, and NEW at --jobs 1 against --jobs 2
#    (FARM_PAPER_RUNS pairs, default 4), each with its own built-in grids.
# Needs farm-bench (the lab's whole-process timer) and python3.
set -euo pipefail
new="$(realpath "${1:?usage: $0 NEW_EELAB [OLD_EELAB]}")"
old="$(realpath "${2:-$1}")"
runs="${FARM_RUNS:-10}"
command -v farm-bench >/dev/null || { echo "bench-radau: farm-bench is not on PATH" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# sweep.sh BIN METHOD LINKS RUNS: RUNS copies of the case (stop.max_time_s varies and is never reached).
cat >"$tmp/sweep.sh" <<'EOF'
#!/usr/bin/env bash
out="$(mktemp -u /tmp/bench-radau-XXXXXX.csv)"
"$1" sweep --preset snake --set links="$3" --set stop.distance_m=4 --set solver.method="$2" \
  --set solver.rtol=1e-8 --set solver.atol=1e-8 stop.max_time_s=1000:$((999 + $4)):1 --jobs 1 --out "$out" \
  >/dev/null 2>&1
rc=$?; rm -f "$out"; exit $rc
EOF
cat >"$tmp/paper.sh" <<'EOF'
#!/usr/bin/env bash
d="$(mktemp -d)"; "$1" paper --out "$d" --jobs "$2" >/dev/null 2>&1; rc=$?; rm -rf "$d"; exit $rc
EOF
chmod +x "$tmp/sweep.sh" "$tmp/paper.sh"

# median CPU seconds of A and B from a farm-bench report on stdin: "A_cpu B_cpu A/B_wall"
medians() { awk '/^A cpu s/ {a=$5} /^B cpu s/ {b=$5} /^A\/B wall/ {r=$4} END {print a, b, r}'; }

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); NEW $new, OLD $old"
echo "== per run (ms CPU), NEW radau against OLD bdf, $runs alternated pairs per figure"
for n in 5 10 20; do
  read -r a40 b40 _ < <(farm-bench -n "$runs" --vs "$tmp/sweep.sh $old bdf $n 40" -- "$tmp/sweep.sh" "$new" radau "$n" 40 | medians)
  read -r a1 b1 _ < <(farm-bench -n "$runs" --vs "$tmp/sweep.sh $old bdf $n 1" -- "$tmp/sweep.sh" "$new" radau "$n" 1 | medians)
  python3 -c "
a40, b40, a1, b1 = $a40, $b40, $a1, $b1
ra, rb = (a40 - a1) / 39 * 1e3, (b40 - b1) / 39 * 1e3
print(f'  n={$n:>2}: radau {ra:5.2f} ms, bdf {rb:5.2f} ms, ratio {ra / rb:.2f}  (40 runs {a40:.3f} / {b40:.3f} s, 1 run {a1:.3f} / {b1:.3f} s)')"
done
echo "   (load $(cut -d' ' -f1 /proc/loadavg))"

echo "== steps, evaluations and accuracy (NEW), energy against bdf 1e-10"
for n in 5 10 20; do
  for mt in bdf:1e-10 bdf:1e-8 radau:1e-8 radau:1e-10; do
    "$new" simulate --preset snake --set output.rate_hz=0 --set links=$n --set solver.method=${mt%%:*} \
      --set solver.rtol=${mt#*:} --set solver.atol=${mt#*:} >"$tmp/sim.$n.$mt.json"
  done
  python3 - "$n" "$tmp" <<'PY'
import json, sys
n, tmp = sys.argv[1:]
ref = json.load(open(f"{tmp}/sim.{n}.bdf:1e-10.json"))
for mt in ("bdf:1e-8", "radau:1e-8", "radau:1e-10"):
    r = json.load(open(f"{tmp}/sim.{n}.{mt}.json")); s = r["solver"]
    print(f"  n={n:>2} {mt:<12} steps {s['steps']:5d} rhs {s['rhs_evals']:5d} jac {s['jacobian_evals']:3d} "
          f"fails {s['failed_steps']:3d}  |E-E(bdf 1e-10)|/E {abs(r['energy_j'] - ref['energy_j']) / ref['energy_j']:.1e}  "
          f"|t-t(bdf 1e-10)|/t {abs(r['time_s'] - ref['time_s']) / ref['time_s']:.1e}")
PY
done

paper_runs="${FARM_PAPER_RUNS:-4}"
echo "== eelab paper, $paper_runs alternated pairs (s: CPU A, CPU B, wall A/B)"
echo "  NEW --jobs 2 against OLD --jobs 2: $(farm-bench -n "$paper_runs" --timeout 600 --vs "$tmp/paper.sh $old 2" -- "$tmp/paper.sh" "$new" 2 | medians)"
echo "  NEW --jobs 2 against NEW --jobs 1: $(farm-bench -n "$paper_runs" --timeout 600 --vs "$tmp/paper.sh $new 1" -- "$tmp/paper.sh" "$new" 2 | medians)"
farm-bench -n 1 --warmup 0 -- "$tmp/paper.sh" "$new" 2 | awk '/^A wall s/ {print "  NEW --jobs 2 wall (one more run): " $5 " s"}'
echo "   (load $(cut -d' ' -f1 /proc/loadavg))"
