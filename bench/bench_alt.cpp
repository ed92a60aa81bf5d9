// EXPERIMENTAL: the optimisations suggested in docs/benchmarks.md, measured against the
// production code in the same binary (same compiler flags, same state, same machine load).
//
//   BM_Accel/ref/n            SnakeModel::accelerations (production)
//   BM_Accel/fast/n           FastSnake<Dynamic> (O(n) K operators, lower-triangle M_θ, LLT)
//   BM_Accel/fast_lu/n        the same with partial-pivoting LU (isolates LLT vs LU)
//   BM_Accel/fast_fixed/n     FastSnake<n> (compile-time size), n = 5, 10, 20
//   BM_Rhs/ref|fast|fast_fixed/n       the full RHS (gait + PD + accelerations)
//   BM_Quad/ref|fast/10       quadrature_rhs at a state the last rhs did not see (as in CVODES)
//   BM_Run/ref|fast|fast_fixed/<method>/tol/rate   full simulate() of the n = 10 run
//
// Accuracy counters: rel_err = max|a_fast − a_ref| / max|a_ref| at the benchmark state;
// run counters: d_energy_rel (|E_fast − E_ref| / |E_ref|), d_time_s (|t_fast − t_ref|).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "bench/bench_common.hpp"
#include "bench/snake_fast.hpp"
#include "bench/snake_fast_system.hpp"
#include "sim/simulate.hpp"

namespace eelab::bench {
namespace {

struct RefAccel {
  SnakeSystem sys;
  std::vector<double> x;
  Eigen::VectorXd u, acc;
  SnakeWorkspace ws;
  explicit RefAccel(int n) : sys(snake_spec(n)), x(snake_state(sys)), acc(n + 2), ws(n) {
    u = sys.control(kRhsTime, x.data());
  }
  void eval() {
    const Eigen::Map<const Eigen::VectorXd> xs(x.data(), x.size());
    sys.model().accelerations(xs, u, ws, acc);
  }
  double fluid() {
    const Eigen::Map<const Eigen::VectorXd> xs(x.data(), x.size());
    return sys.model().fluid_power(xs, acc, ws);
  }
};

template <int N>
void accel_fast(benchmark::State& state, int n, FastOptions opt) {
  RefAccel ref(n);
  ref.eval();
  const double ref_fluid = ref.fluid();
  FastSnake<N> fast(snake_spec(n).params, opt);
  Eigen::VectorXd acc(n + 2);
  double fluid = 0;
  fast.accelerations(ref.x.data(), ref.u.data(), acc.data(), &fluid);
  state.counters["rel_err"] = (acc - ref.acc).cwiseAbs().maxCoeff() / ref.acc.cwiseAbs().maxCoeff();
  state.counters["fluid_rel_err"] = std::abs(fluid - ref_fluid) / std::abs(ref_fluid);
  for (auto _ : state) {
    fast.accelerations(ref.x.data(), ref.u.data(), acc.data());
    benchmark::DoNotOptimize(acc.data());
    benchmark::ClobberMemory();
  }
}

void accel_ref(benchmark::State& state, int n) {
  RefAccel ref(n);
  for (auto _ : state) {
    ref.eval();
    benchmark::DoNotOptimize(ref.acc.data());
    benchmark::ClobberMemory();
  }
}

template <class System>
void rhs_bench(benchmark::State& state, System& sys, const std::vector<double>& x) {
  std::vector<double> xdot(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.rhs(kRhsTime, x.data(), xdot.data()));
    benchmark::ClobberMemory();
  }
}

void rhs_ref(benchmark::State& state, int n) {
  SnakeSystem sys(snake_spec(n));
  rhs_bench(state, sys, snake_state(sys));
}

template <int N>
void rhs_fast(benchmark::State& state, int n) {
  FastSnakeSystem<N> sys(snake_spec(n));
  const std::vector<double> x = snake_state(sys.reference());
  // Accuracy of the whole RHS against SnakeSystem::rhs.
  std::vector<double> a(x.size()), b(x.size());
  sys.reference().rhs(kRhsTime, x.data(), a.data());
  sys.rhs(kRhsTime, x.data(), b.data());
  double err = 0, scale = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    err = std::max(err, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  state.counters["rel_err"] = err / scale;
  rhs_bench(state, sys, x);
}

template <class System>
void quad_bench(benchmark::State& state, System& sys, const std::vector<double>& x) {
  std::vector<double> q(sys.quadrature_size());
  // Alternate two times: every call is a cache miss (as in CVODES, see bench_rhs.cpp).
  const double t[2] = {kRhsTime, kRhsTime + 1e-3};
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.quadrature_rhs(t[k], x.data(), q.data()));
    k ^= 1;
    benchmark::ClobberMemory();
  }
}

// ---- full runs ----

std::string tol_name(double tol) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", tol);
  return buf;
}

enum class Impl { ref, fast, fast_fixed };

std::unique_ptr<RobotSystem> make_system(Impl impl, const RunSpec& spec) {
  switch (impl) {
    case Impl::ref: return std::make_unique<SnakeSystem>(spec.snake);
    case Impl::fast: return std::make_unique<FastSnakeSystem<Eigen::Dynamic>>(spec.snake);
    case Impl::fast_fixed: return std::make_unique<FastSnakeSystem<10>>(spec.snake);
  }
  return nullptr;
}

void run_bench(benchmark::State& state, Impl impl, RunSpec spec) {
  {
    const RunResult ref = simulate(spec);
    auto sys = make_system(impl, spec);
    const RunResult r = simulate(*sys, spec.stop, spec.solver, spec.output);
    state.counters["d_energy_rel"] = std::abs(r.energy_j - ref.energy_j) / std::abs(ref.energy_j);
    state.counters["d_time_s"] = std::abs(r.time_s - ref.time_s);
    state.counters["steps"] = static_cast<double>(r.stats.steps);
    state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
    state.counters["audit_residual"] = r.audit.residual;
    state.SetLabel(to_string(r.status));
  }
  for (auto _ : state) {
    auto sys = make_system(impl, spec);
    RunResult r = simulate(*sys, spec.stop, spec.solver, spec.output);
    benchmark::DoNotOptimize(r.energy_j);
    benchmark::ClobberMemory();
  }
}

void register_all() {
  using benchmark::RegisterBenchmark;
  for (int n : {5, 10, 20, 50, 200}) {
    const std::string sn = std::to_string(n);
    RegisterBenchmark(("BM_Accel/ref/" + sn).c_str(), accel_ref, n);
    // Each suggestion switched off in turn, to show what it contributes.
    RegisterBenchmark(("BM_Accel/fast/" + sn).c_str(), accel_fast<Eigen::Dynamic>, n, FastOptions{});
    RegisterBenchmark(("BM_Accel/fast_eigen_llt/" + sn).c_str(), accel_fast<Eigen::Dynamic>, n,
                      FastOptions{MassSolver::eigen_llt, true});
    RegisterBenchmark(("BM_Accel/fast_lu/" + sn).c_str(), accel_fast<Eigen::Dynamic>, n,
                      FastOptions{MassSolver::lu, true});
    RegisterBenchmark(("BM_Accel/fast_colwise/" + sn).c_str(), accel_fast<Eigen::Dynamic>, n,
                      FastOptions{MassSolver::cholesky, false});
  }
  RegisterBenchmark("BM_Accel/fast_fixed/5", accel_fast<5>, 5, FastOptions{});
  RegisterBenchmark("BM_Accel/fast_fixed/10", accel_fast<10>, 10, FastOptions{});
  RegisterBenchmark("BM_Accel/fast_fixed/20", accel_fast<20>, 20, FastOptions{});
  for (int n : {5, 10, 20, 50, 200}) {
    const std::string sn = std::to_string(n);
    RegisterBenchmark(("BM_Rhs/ref/" + sn).c_str(), rhs_ref, n);
    RegisterBenchmark(("BM_Rhs/fast/" + sn).c_str(), rhs_fast<Eigen::Dynamic>, n);
  }
  RegisterBenchmark("BM_Rhs/fast_fixed/10", rhs_fast<10>, 10);
  RegisterBenchmark("BM_Quad/ref/10", [](benchmark::State& st) {
    SnakeSystem sys(snake_spec(10));
    quad_bench(st, sys, snake_state(sys));
  });
  RegisterBenchmark("BM_Quad/fast/10", [](benchmark::State& st) {
    FastSnakeSystem<> sys(snake_spec(10));
    quad_bench(st, sys, snake_state(sys.reference()));
  });

  struct Case {
    SolverMethod method;
    double tol, rate;
  };
  const Case cases[] = {{SolverMethod::bdf, 1e-4, 0}, {SolverMethod::bdf, 1e-8, 0}, {SolverMethod::rk45, 1e-8, 0},
                        {SolverMethod::bdf, 1e-8, 50}};
  const std::pair<Impl, const char*> impls[] = {{Impl::ref, "ref"}, {Impl::fast, "fast"},
                                                {Impl::fast_fixed, "fast_fixed"}};
  for (const Case& c : cases)
    for (const auto& [impl, name] : impls) {
      const std::string bn = std::string("BM_Run/") + name + "/" + to_string(c.method) + "/tol:" + tol_name(c.tol) +
                             "/rate:" + std::to_string(static_cast<int>(c.rate));
      RegisterBenchmark(bn.c_str(), run_bench, impl, snake_run_spec(c.method, c.tol, c.rate))
          ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace
}  // namespace eelab::bench

int main(int argc, char** argv) {
  eelab::bench::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
