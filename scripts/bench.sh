#!/usr/bin/env bash
# Build the Release benchmarks in build-bench/ and run them with repetitions, then print a table
# of medians, the ratios of docs/benchmarks.md and the target checks.
#
#   scripts/bench.sh            eelab_bench_rhs + eelab_bench_run (the documented benchmarks)
#   scripts/bench.sh --alt      also eelab_bench_alt and eelab_bench_cvodes (experiments:
#                               mass-matrix solvers, CVODES linear-solver variants)
#   scripts/bench.sh --no-build run the already built binaries
#   scripts/bench.sh --report   only print the table from the JSON of the last runs
#   scripts/bench.sh --issue14 [OLD_BUILD_DIR]
#                               the figures of docs/benchmarks.md "Issue 14": instruction counts
#                               (valgrind callgrind, load-independent) of `eelab simulate` of the
#                               n = 5, 10, 20 snake at bdf 1e-8 and its energy against a 1e-10 run,
#                               the CVODES levers (eelab_bench_cvodes BM_Cvodes14 counters), the
#                               explicit, IMEX and ESDIRK methods (BM_Erk14, BM_Imex14, BM_Dirk14; rk45 / adams processes
#                               under callgrind), the run
#                               benchmarks of this build and OLD_BUILD_DIR alternated (BM_SnakeRunLinks,
#                               BENCH_AB_ROUNDS rounds, default 4), and `eelab paper` / `eelab sweep`
#                               wall and CPU time at --jobs 1 and 2 alternated (BENCH_PAPER_ROUNDS, 2);
#                               the start-up of `eelab --version`, of a 1 cm `eelab simulate` and
#                               of `eelab serve|optimize --help` (goal 2), the builds alternated (BENCH_STARTUP_PAIRS, 30); and
#                               scripts/bench-radau.sh: the run with solver radau against OLD's
#                               bdf, and eelab paper (goals 1 and 4 since radau)
#
# Environment: BENCH_REPS (default 5), BENCH_MIN_TIME (seconds per repetition, default: the
# library's 0.5), BENCH_FILTER (regex passed as --benchmark_filter), BENCH_JOBS (default 2; the
# machine is shared, do not raise it), BUILD_DIR (default build-bench), BENCH_MAX_LOAD (if set,
# wait up to BENCH_WAIT_S seconds, default 600, for the 1-minute load average to drop below it).
# JSON results are kept in $BUILD_DIR/bench-results/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
reps="${BENCH_REPS:-5}"
jobs="${BENCH_JOBS:-2}"
alt=0
issue14=0
old_build=""
do_build=1
report_only=0
for arg in "$@"; do
  case "$arg" in
    --alt) alt=1 ;;
    --no-build) do_build=0 ;;
    --report) report_only=1; do_build=0 ;;
    --issue14) issue14=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) if [[ $issue14 == 1 && -z "$old_build" && -d "$arg" ]]; then old_build="$arg"; else
         echo "unknown argument: $arg" >&2; exit 2; fi ;;
  esac
done

targets=(eelab_bench_rhs eelab_bench_run)
[[ $alt == 1 ]] && targets+=(eelab_bench_alt eelab_bench_cvodes)
[[ $issue14 == 1 ]] && targets=(eelab eelab_bench_run eelab_bench_cvodes)

if [[ $do_build == 1 ]]; then
  # Tests are not needed for benchmarking (and may be mid-edit): configure them off here.
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DEELAB_BUILD_BENCH=ON -DEELAB_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j"$jobs" --target "${targets[@]}"
fi

out="$build/bench-results"
mkdir -p "$out"

if [[ $issue14 == 1 ]]; then
  echo "machine: $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
  bins=("$build")
  [[ -n "$old_build" ]] && bins=("$old_build" "$build")
  echo "== instructions (callgrind Ir) of eelab simulate, snake bdf 1e-8, output off; energy vs 1e-10"
  echo "   (the process alone: eelab simulate with stop.max_time_s = 1e-4, subtract it)"
  for b in "${bins[@]}"; do
    for n in 0 5 10 20; do
      set_n=(--set links="${n/#0/10}")
      [[ $n == 0 ]] && set_n+=(--set stop.max_time_s=0.0001)
      log="$out/callgrind.$n.log"
      valgrind --tool=callgrind --callgrind-out-file=/dev/null "$b/eelab" simulate --preset snake \
        --set output.rate_hz=0 "${set_n[@]}" >"$out/sim.$n.json" 2>"$log"
      ir=$(grep -o 'Collected : [0-9]*' "$log" | grep -o '[0-9]*$')
      fine=""
      if [[ $n != 0 ]]; then
        "$b/eelab" simulate --preset snake --set output.rate_hz=0 --set links=$n --set solver.rtol=1e-10 \
          --set solver.atol=1e-10 >"$out/sim.$n.fine.json"
      fi
      python3 - "$b" "$n" "$ir" "$out/sim.$n.json" "$out/sim.$n.fine.json" <<'PY'
import json, sys
b, n, ir, a, f = sys.argv[1:]
if n == "0":
    print(f"  {b:<40} process alone          Ir {int(ir)/1e6:8.1f} M"); sys.exit()
r = json.load(open(a)); s = r["solver"]; e10 = json.load(open(f))["energy_j"]
print(f"  {b:<40} n={n:>2} Ir {int(ir)/1e6:8.1f} M  steps {s['steps']:5d} rhs {s['rhs_evals']:5d} "
      f"fails {s['failed_steps']:3d}  E {r['energy_j']:.10f}  |E-E(1e-10)|/E {abs(r['energy_j']-e10)/e10:.2e}  "
      f"max_speed {r['max_speed_m_s']:.9f}")
PY
    done
  done
  echo "== CVODES levers (bare loop, counters deterministic; times under the current load)"
  "$build/bench/eelab_bench_cvodes" --benchmark_filter='BM_Cvodes14' --benchmark_min_time=0.05 \
    --benchmark_out="$out/cvodes14.json" --benchmark_out_format=json >/dev/null
  python3 - "$out/cvodes14.json" <<'PY'
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    print(f"  {b['name']:<46} cpu {b['cpu_time']:6.2f} ms  steps {b['steps']:5.0f} rhs {b['rhs_evals']:5.0f} "
          f"newton {b['newton_iters']:5.0f} jac {b['jac_evals']:3.0f} fails {b['err_fails']:3.0f} "
          f"|dE(1e-10)| {b['d_energy_1e10']:.2e} J")
PY
  echo "== explicit and IMEX methods (is the snake stiff?): bare ERKStep / ARKStep / odeint loops, eelab simulate rk45 / adams"
  "$build/bench/eelab_bench_cvodes" --benchmark_filter='BM_Erk14|BM_Imex14|BM_Dirk14' --benchmark_min_time=0.01 \
    --benchmark_out="$out/erk14.json" --benchmark_out_format=json >/dev/null
  python3 - "$out/erk14.json" <<'PY'
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    print(f"  {b['name']:<36} cpu {b['cpu_time']:8.2f} ms  steps {b['steps']:7.0f} rhs {b['rhs_evals']:7.0f} "
          f"fails {b['err_fails']:5.0f} newton {b.get('newton_iters', 0):6.0f}  "
          f"|E-E(1e-10)|/E {b['d_energy_1e10_rel']:.2e}")
PY
  for n in 5 10 20; do
    for mt in rk45:1e-6 rk45:1e-8 adams:1e-8; do
      log="$out/callgrind.$n.${mt/:/.}.log"
      valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/eelab" simulate --preset snake \
        --set output.rate_hz=0 --set links=$n --set solver.method=${mt%%:*} --set solver.rtol=${mt#*:} \
        --set solver.atol=${mt#*:} >"$out/sim.$n.$mt.json" 2>"$log"
      python3 - "$n" "$mt" "$(grep -o 'Collected : [0-9]*' "$log" | grep -o '[0-9]*$')" "$out/sim.$n.$mt.json" \
        "$out/sim.$n.fine.json" <<'PY'
import json, sys
n, mt, ir, a, f = sys.argv[1:]
r = json.load(open(a)); s = r["solver"]; e10 = json.load(open(f))["energy_j"]
print(f"  n={n:>2} {mt:<10} Ir {int(ir)/1e6:8.1f} M  steps {s['steps']:6d} rhs {s['rhs_evals']:6d} "
      f"fails {s['failed_steps']:3d}  |E-E(1e-10)|/E {abs(r['energy_j']-e10)/e10:.2e}")
PY
    done
  done
  echo "== the n = 10 run (and BM_SnakeRunLinks where the build has it), builds alternated"
  echo "   (CPU / wall medians of 3 repetitions per round)"
  for r in $(seq "${BENCH_AB_ROUNDS:-4}"); do
    for b in "${bins[@]}"; do
      echo "  round $r $b load $(cut -d' ' -f1 /proc/loadavg)"
      "$b/bench/eelab_bench_run" --benchmark_filter='BM_SnakeRun/bdf/tol:1e-08/rate:0$|BM_SnakeRunLinks' \
        --benchmark_repetitions=3 \
        --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/ {print "    " $1, "wall", $2, "cpu", $4, $5}'
    done
  done
  echo "== start-up (goal 2): eelab --version and a 1 cm snake run, the builds alternated run by run"
  echo "   (BENCH_STARTUP_PAIRS rounds, default 30; medians, and the median of the ratios round by round)"
  python3 - "${BENCH_STARTUP_PAIRS:-30}" "${bins[@]}" <<'PY'
import os, resource, statistics, subprocess, sys, time
rounds, builds = int(sys.argv[1]), sys.argv[2:]
def once(cmd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN); t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
    t1 = time.perf_counter(); r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return t1 - t0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
# serve and optimize run the programs eelab-serve and eelab-optimize (cli/sibling_program.hpp):
# their rows are the cost moved there, eelab's start added to the program's.
for name, args in (("--version", ["--version"]),
                   ("simulate 1 cm", ["simulate", "--preset", "snake", "--set", "stop.distance_m=0.01"]),
                   ("serve --help", ["serve", "--help"]), ("optimize --help", ["optimize", "--help"])):
    wall = {b: [] for b in builds}; cpu = {b: [] for b in builds}
    for b in builds: once([b + "/eelab"] + args)  # warm-up
    for _ in range(rounds):
        for b in builds:
            w, c = once([b + "/eelab"] + args); wall[b].append(w); cpu[b].append(c)
    for b in builds:
        print(f"  {name:<15} {b}: wall {statistics.median(wall[b]) * 1e3:6.1f} ms, cpu {statistics.median(cpu[b]) * 1e3:6.1f} ms")
    if len(builds) == 2:
        ratios = [n / o for o, n in zip(wall[builds[0]], wall[builds[1]])]
        print(f"  {name:<15} new/old wall, median of {rounds} rounds: {statistics.median(ratios):.2f} (load {os.getloadavg()[0]:.1f})")
PY
  echo "== eelab paper (479 runs) and eelab sweep (54 snake runs) at --jobs 1 and 2, alternated"
  tmp="$(mktemp -d)"
  for r in $(seq "${BENCH_PAPER_ROUNDS:-2}"); do
    for j in 1 2; do
      /usr/bin/time -f "  paper --jobs $j: wall %e s, cpu %U+%S s (load $(cut -d' ' -f1 /proc/loadavg))" \
        "$build/eelab" paper --out "$tmp/paper" --jobs $j --quiet
      /usr/bin/time -f "  sweep --jobs $j: wall %e s, cpu %U+%S s (54 runs, load $(cut -d' ' -f1 /proc/loadavg))" \
        "$build/eelab" sweep --preset snake links=5,10,20 gait.pattern=lateral,eel gait.alpha_deg=20,30,40 \
        gait.omega_deg_s=90,120,150 \
        --jobs $j --quiet --out "$tmp/sweep.csv" --overwrite
    done
  done
  rm -rf "$tmp"
  echo "== goal 1 with radau, and eelab paper with radau (scripts/bench-radau.sh; needs farm-bench)"
  if command -v farm-bench >/dev/null; then
    "$root/scripts/bench-radau.sh" "$build/eelab" "${old_build:+$old_build/eelab}"
  else
    echo "  skipped: farm-bench is not on PATH"
  fi
  exit 0
fi
flags=(--benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true)
[[ -n "${BENCH_MIN_TIME:-}" ]] && flags+=(--benchmark_min_time="$BENCH_MIN_TIME")
[[ -n "${BENCH_FILTER:-}" ]] && flags+=(--benchmark_filter="$BENCH_FILTER")

jsons=()
if [[ $report_only == 1 ]]; then
  for t in eelab_bench_rhs eelab_bench_run eelab_bench_alt eelab_bench_cvodes; do
    [[ -f "$out/$t.json" ]] && jsons+=("$out/$t.json")
  done
else
  if [[ -n "${BENCH_MAX_LOAD:-}" ]]; then
    waited=0
    while awk -v max="$BENCH_MAX_LOAD" '{ exit !($1 >= max) }' /proc/loadavg && (( waited < ${BENCH_WAIT_S:-600} )); do
      sleep 10; waited=$((waited + 10))
    done
    echo "waited ${waited}s for load < $BENCH_MAX_LOAD"
  fi
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), load: $(cut -d' ' -f1-3 /proc/loadavg)"
  for t in "${targets[@]}"; do
    json="$out/$t.json"
    echo "== $t ${flags[*]}"
    "$build/bench/$t" "${flags[@]}" --benchmark_out="$json" --benchmark_out_format=json >/dev/null
    jsons+=("$json")
  done
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
fi

python3 - "${jsons[@]}" <<'EOF'
import json, sys

def fmt_t(ns):
    if ns >= 1e6: return f"{ns / 1e6:9.3f} ms"
    if ns >= 1e3: return f"{ns / 1e3:9.3f} us"
    return f"{ns:9.1f} ns"

to_ns = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
med, cv, ctr = {}, {}, {}
order = []
for path in sys.argv[1:]:
    data = json.load(open(path))
    for b in data["benchmarks"]:
        name, agg = b.get("run_name", b["name"]), b.get("aggregate_name", "")
        if agg == "median":
            med[name] = (b["real_time"] * to_ns[b["time_unit"]], b["cpu_time"] * to_ns[b["time_unit"]])
            ctr[name] = {k: v for k, v in b.items() if k not in (
                "name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "aggregate_name",
                "aggregate_unit", "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                "per_family_instance_index", "label", "error_occurred", "error_message")}
            order.append(name)
        elif agg == "cv":
            cv[name] = b["real_time"]
    ctx = data["context"]

keep = ("steps", "rhs_evals", "jac_evals", "err_fails", "quad_calls", "quad_at_last_rhs", "t_end_s", "energy_j", "audit_residual", "reached",
        "rhs_us_per_call", "quad_us_per_call", "rhs_ms_per_run", "quad_ms_per_run", "rel_err",
        "d_energy_rel", "max_abs_diff_vs_closed_form")
print()
print(f"{'benchmark (median of reps)':<44} {'wall':>12} {'cpu':>12} {'cv(wall)':>8}  counters")
for name in order:
    w, c = med[name]
    extra = " ".join(f"{k}={ctr[name][k]:.4g}" for k in keep if k in ctr[name])
    print(f"{name:<44} {fmt_t(w):>12} {fmt_t(c):>12} {100 * cv.get(name, 0):7.1f}%  {extra}")

def get(name, i=0):
    return med[name][i] if name in med else None

def ratio(a, b):  # "wall x / cpu y" for two benchmark names
    if a not in med or b not in med: return None
    return f"{med[a][0] / med[b][0]:6.2f}x wall {med[a][1] / med[b][1]:6.2f}x cpu"

def line(label, a, b, note=""):
    r = ratio(a, b)
    if r: print(f"  {label:<62} {r}{note}")

print("\nratios of medians (wall and cpu; they agree when the machine is quiet):")
for n in (5, 10, 20):
    line(f"n={n}: Newton-Euler / closed-form accelerations", f"BM_NewtonEuler/{n}", f"BM_SnakeAccelerations/{n}")
    line(f"n={n}: Newton-Euler / full RHS (gait + PD + closed form)", f"BM_NewtonEuler/{n}", f"BM_SnakeRhs/{n}")
line("n=10 run 1e-8: rk45 / bdf", "BM_SnakeRun/rk45/tol:1e-08/rate:0", "BM_SnakeRun/bdf/tol:1e-08/rate:0")
line("n=10 run 1e-8: adams / bdf", "BM_SnakeRun/adams/tol:1e-08/rate:0", "BM_SnakeRun/bdf/tol:1e-08/rate:0")
line("n=10 run bdf: 1e-8 / 1e-4", "BM_SnakeRun/bdf/tol:1e-08/rate:0", "BM_SnakeRun/bdf/tol:1e-04/rate:0")
line("n=10 run bdf 1e-8: 50 Hz output / no output", "BM_SnakeRun/bdf/tol:1e-08/rate:50",
     "BM_SnakeRun/bdf/tol:1e-08/rate:0")
line("ROV run 1e-8: bdf / rk45", "BM_RovRun/bdf/tol:1e-08/rate:0", "BM_RovRun/rk45/tol:1e-08/rate:0")
bdf8 = "BM_SnakeRun/bdf/tol:1e-08/rate:0"
if bdf8 in med:
    print(f"  n=10 run bdf 1e-8 vs the 2.5 s SciPy run: {2.5e9 / med[bdf8][0]:.0f}x wall, "
          f"{2.5e9 / med[bdf8][1]:.0f}x cpu (goal >= 200x)")

# Experiments (scripts/bench.sh --alt): the mass-matrix solvers, and CVODES variants of the run.
for n in (5, 10, 20, 32, 33, 50, 200):
    for alt in ("eigen_llt", "lu"):
        line(f"mass solve n={n}: {alt} / hand-written Cholesky", f"BM_MassSolve/{alt}/{n}", f"BM_MassSolve/hand/{n}")
for v in ("ls:hand/qerr:1/maxord:5", "ls:eigen/qerr:1/maxord:5", "ls:sundials/qerr:0/maxord:5",
          "ls:sundials/qerr:1/maxord:3"):
    line(f"bare CVODES: {v} / sundials dense", f"BM_Cvodes/ref/{v}", "BM_Cvodes/ref/ls:sundials/qerr:1/maxord:5")

print("\ntargets (wall / cpu medians):")
def target(label, name, limit_ns):
    if name in med:
        w, c = med[name]
        print(f"  {label:<28} {fmt_t(w).strip():>12} / {fmt_t(c).strip():>12}   "
              f"{'MET' if w < limit_ns else 'NOT MET'} (wall), {'MET' if c < limit_ns else 'NOT MET'} (cpu)")
target("RHS n=10 < 3 us", "BM_SnakeRhs/10", 3e3)
target("n=10 run bdf 1e-8 < 12 ms", bdf8, 12e6)
print(f"\n(JSON in {sys.argv[1].rsplit('/', 1)[0]}; library built as {ctx.get('library_build_type', '?')})")
EOF
