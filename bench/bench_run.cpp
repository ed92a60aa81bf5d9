// Full-run benchmarks: one iteration = one complete eelab::simulate(const RunSpec&), including
// the construction of the robot system and the integrator, output sampling and the result.
//
//   BM_SnakeRun/<method>/tol:<tol>/rate:<Hz>   n = 10, RunSpec defaults (lateral, α = 30°,
//                                              ω = 120°/s, δ = 40°, 4 m Euclidean)
//   BM_RovRun/<method>/tol:<tol>/rate:<Hz>     RovSpec defaults (τx = 2000 N), rise 4 m, max 600 s
//   BM_SnakeRunLinks/bdf/tol:1e-08/n:<n>      the same run for n = 5, 10, 20 links (issue 14)
//   BM_SnakeRunProfile/...                     diagnostic: the same run through a decorator
//                                              that times every rhs / quadrature call
//
// Counters (per run, from one untimed run before the loop; the runs are deterministic):
//   steps, rhs_evals (SolverStats: CVODES rhs + finite-difference-Jacobian rhs; rk45 counts
//   system calls), jac_evals, err_fails, rhs_calls / quad_calls (counted at the OdeSystem
//   boundary), quad_at_last_rhs (quadrature calls at the (t, x) of the preceding rhs, i.e. that
//   can reuse its accelerations), t_end_s (simulated time), energy_j (actuator work),
//   audit_residual (energy-balance residual), reached (1 = distance reached), samples.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "bench/bench_common.hpp"
#include "sim/simulate.hpp"

namespace eelab::bench {
namespace {

std::string tol_name(double tol) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", tol);
  return buf;
}

std::string run_name(const char* base, SolverMethod method, double tol, double rate_hz) {
  return std::string(base) + "/" + to_string(method) + "/tol:" + tol_name(tol) +
         "/rate:" + std::to_string(static_cast<int>(rate_hz));
}

void add_stats(benchmark::State& state, const RunSpec& spec) {
  auto sys = make_robot_system(spec);
  CountingSystem counting(*sys, false);
  const RunResult r = simulate(counting, spec.stop, spec.solver, spec.output);
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.stats.jacobian_evals);
  state.counters["err_fails"] = static_cast<double>(r.stats.failed_steps);
  state.counters["rhs_calls"] = static_cast<double>(counting.rhs_calls);
  state.counters["quad_calls"] = static_cast<double>(counting.quad_calls);
  state.counters["quad_at_last_rhs"] = static_cast<double>(counting.quad_at_last_rhs);
  state.counters["t_end_s"] = r.time_s;
  state.counters["energy_j"] = r.energy_j;
  state.counters["audit_residual"] = r.audit.residual;
  state.counters["reached"] = r.reached ? 1.0 : 0.0;
  state.counters["samples"] = static_cast<double>(r.samples.size());
  state.SetLabel(to_string(r.status));
}

void run_benchmark(benchmark::State& state, RunSpec spec) {
  add_stats(state, spec);
  for (auto _ : state) {
    RunResult r = simulate(spec);
    benchmark::DoNotOptimize(r.energy_j);
    benchmark::ClobberMemory();
  }
}

// Diagnostic: how the run time splits between the robot callbacks and everything else
// (CVODES / odeint internals, dense output, root finding, sampling). The clock reads add
// ~50 ns per callback, so the total is slightly above BM_SnakeRun.
void profile_benchmark(benchmark::State& state, RunSpec spec) {
  double rhs_s = 0, quad_s = 0;
  long rhs_n = 0, quad_n = 0;
  for (auto _ : state) {
    auto sys = make_robot_system(spec);
    CountingSystem timed(*sys, true);
    RunResult r = simulate(timed, spec.stop, spec.solver, spec.output);
    benchmark::DoNotOptimize(r.energy_j);
    rhs_s += timed.rhs_seconds;
    quad_s += timed.quad_seconds;
    rhs_n += timed.rhs_calls;
    quad_n += timed.quad_calls;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["rhs_ms_per_run"] = 1e3 * rhs_s / it;
  state.counters["quad_ms_per_run"] = 1e3 * quad_s / it;
  state.counters["rhs_us_per_call"] = 1e6 * rhs_s / static_cast<double>(rhs_n);
  state.counters["quad_us_per_call"] = 1e6 * quad_s / static_cast<double>(quad_n);
}

void register_all() {
  struct Case {
    SolverMethod method;
    double tol;
    double rate_hz;
  };
  // rate 0 (no time series) is the headline configuration: it measures the integration alone.
  // The 50 Hz variants (the RunSpec default) show what output sampling adds.
  const Case snake_cases[] = {
      {SolverMethod::bdf, 1e-4, 0.0},   {SolverMethod::bdf, 1e-8, 0.0},  {SolverMethod::rk45, 1e-8, 0.0},
      {SolverMethod::adams, 1e-8, 0.0},  // CVODES Adams (functional iteration), for comparison
      {SolverMethod::bdf, 1e-4, 50.0},  {SolverMethod::bdf, 1e-8, 50.0}, {SolverMethod::rk45, 1e-8, 50.0},
  };
  for (const Case& c : snake_cases) {
    benchmark::RegisterBenchmark(run_name("BM_SnakeRun", c.method, c.tol, c.rate_hz).c_str(), run_benchmark,
                                 snake_run_spec(c.method, c.tol, c.rate_hz))
        ->Unit(benchmark::kMillisecond);
  }
  for (int links : {5, 10, 20}) {
    RunSpec spec = snake_run_spec(SolverMethod::bdf, 1e-8, 0.0);
    spec.snake = snake_spec(links);
    benchmark::RegisterBenchmark(("BM_SnakeRunLinks/bdf/tol:1e-08/n:" + std::to_string(links)).c_str(), run_benchmark,
                                 spec)
        ->Unit(benchmark::kMillisecond);
  }
  const Case rov_cases[] = {{SolverMethod::bdf, 1e-8, 0.0},
                            {SolverMethod::rk45, 1e-8, 0.0},
                            {SolverMethod::adams, 1e-8, 0.0},
                            {SolverMethod::bdf, 1e-8, 50.0}};
  for (const Case& c : rov_cases) {
    benchmark::RegisterBenchmark(run_name("BM_RovRun", c.method, c.tol, c.rate_hz).c_str(), run_benchmark,
                                 rov_run_spec(c.method, c.tol, c.rate_hz))
        ->Unit(benchmark::kMillisecond);
  }
  for (const Case& c : {Case{SolverMethod::bdf, 1e-8, 0.0}, Case{SolverMethod::rk45, 1e-8, 0.0}}) {
    benchmark::RegisterBenchmark(run_name("BM_SnakeRunProfile", c.method, c.tol, c.rate_hz).c_str(), profile_benchmark,
                                 snake_run_spec(c.method, c.tol, c.rate_hz))
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

void register_benchmarks() { register_all(); }

}  // namespace eelab::bench
