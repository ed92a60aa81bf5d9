// Micro-benchmarks of the snake right-hand side.
//
//   BM_SnakeRhs/n            SnakeSystem::rhs: gait reference + PD control + closed-form
//                            accelerations (the function the integrators call)
//   BM_SnakeAccelerations/n  SnakeModel::accelerations alone (closed form, u given)
//   BM_SnakeAccelerationsAndFluidPower/n  the same with the fluid power as a by-product (what
//                            quadrature_rhs calls on a cache miss)
//   BM_SnakeFluidPower/n     SnakeModel::fluid_power alone (accelerations given)
//   BM_NewtonEuler/n         newton_euler_accelerations (the reference formulation, u given)
//   BM_SnakeControl/n        SnakeSystem::control (gait reference + PD law) alone
//   BM_RhsClosedForm/n       what SnakeSystem::rhs does (control + copy of the velocities +
//                            accelerations) with the closed form (SnakeModel), for every n of the
//                            crossover scan (issue 14 goal 3, scripts/bench-articulated.sh)
//   BM_RhsArticulated/n      the same with the articulated-body recursion (SnakeArticulated)
//   BM_SnakeQuadrature/n/hit SnakeSystem::quadrature_rhs, hit = 1: same (t, x) as the last
//                            rhs (accelerations cached), hit = 0: every call at a new (t, x),
//                            accelerations recomputed (what CVODES does: it evaluates the
//                            quadrature at the corrected state, which no rhs call has seen)
//
// Every benchmark evaluates at the fixed state of bench::snake_state and t = 0.37 s.

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <vector>

#include "bench/bench_common.hpp"
#include "models/snake_articulated.hpp"
#include "models/snake_newton_euler.hpp"
#include "sim/snake_system.hpp"

namespace eelab::bench {
namespace {

void BM_SnakeRhs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> x = snake_state(sys);
  std::vector<double> xdot(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.rhs(kRhsTime, x.data(), xdot.data()));
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_SnakeAccelerations(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> xv = snake_state(sys);
  const Eigen::Map<const Eigen::VectorXd> x(xv.data(), xv.size());
  const Eigen::VectorXd u = sys.control(kRhsTime, xv.data());
  SnakeWorkspace ws(n);
  Eigen::VectorXd acc(n + 2);
  for (auto _ : state) {
    sys.model().accelerations(x, u, ws, acc);
    benchmark::DoNotOptimize(acc.data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_SnakeAccelerationsAndFluidPower(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> xv = snake_state(sys);
  const Eigen::Map<const Eigen::VectorXd> x(xv.data(), xv.size());
  const Eigen::VectorXd u = sys.control(kRhsTime, xv.data());
  SnakeWorkspace ws(n);
  Eigen::VectorXd acc(n + 2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.model().accelerations_and_fluid_power(x, u, ws, acc));
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_SnakeFluidPower(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> xv = snake_state(sys);
  const Eigen::Map<const Eigen::VectorXd> x(xv.data(), xv.size());
  const Eigen::VectorXd u = sys.control(kRhsTime, xv.data());
  SnakeWorkspace ws(n);
  Eigen::VectorXd acc(n + 2);
  sys.model().accelerations(x, u, ws, acc);
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.model().fluid_power(x, acc, ws));
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_NewtonEuler(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> xv = snake_state(sys);
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(xv.data(), xv.size());
  const Eigen::VectorXd u = sys.control(kRhsTime, xv.data());
  // Sanity: both formulations give the same accelerations at this state.
  SnakeWorkspace ws(n);
  Eigen::VectorXd acc(n + 2);
  sys.model().accelerations(x, u, ws, acc);
  const double diff = (newton_euler_accelerations(sys.model().params(), x, u) - acc).cwiseAbs().maxCoeff();
  for (auto _ : state) {
    Eigen::VectorXd z = newton_euler_accelerations(sys.model().params(), x, u);
    benchmark::DoNotOptimize(z.data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
  state.counters["max_abs_diff_vs_closed_form"] = diff;
}

void BM_SnakeControl(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> x = snake_state(sys);
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.control(kRhsTime, x.data()).data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_SnakeQuadrature(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool hit = state.range(1) != 0;
  SnakeSystem sys(snake_spec(n));
  const std::vector<double> x = snake_state(sys);
  std::vector<double> xdot(x.size()), q(sys.quadrature_size());
  if (hit) sys.rhs(kRhsTime, x.data(), xdot.data());
  // The cache is keyed on (t, x) and also updated by quadrature_rhs itself: for misses,
  // alternate between two times so that no call matches the previous one.
  const double t[2] = {kRhsTime, hit ? kRhsTime : kRhsTime + 1e-3};
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sys.quadrature_rhs(t[k], x.data(), q.data()));
    k ^= 1;
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

// The right-hand side of SnakeSystem::rhs with a given formulation: u = control(t, x), then
// ẋ = [θ̇; ṗ; accelerations(x, u)]. Same state and time as the others.
template <class Model, class Workspace>
void rhs_with(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SnakeSystem sys(snake_spec(n));
  const Model model(sys.model().params());
  Workspace ws(n);
  const std::vector<double> xv = snake_state(sys);
  const Eigen::Map<const Eigen::VectorXd> x(xv.data(), xv.size());
  Eigen::VectorXd xdot(xv.size());
  for (auto _ : state) {
    const Eigen::VectorXd& u = sys.control(kRhsTime, xv.data());
    xdot.head(n + 2) = x.segment(n + 2, n + 2);
    model.accelerations(x, u, ws, xdot.segment(n + 2, n + 2));
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void BM_RhsClosedForm(benchmark::State& state) { rhs_with<SnakeModel, SnakeWorkspace>(state); }
void BM_RhsArticulated(benchmark::State& state) { rhs_with<SnakeArticulated, SnakeArticulatedWorkspace>(state); }

// n of the crossover scan: 2..200, denser where the two formulations cross.
void crossover_ns(benchmark::internal::Benchmark* b) {
  for (int n : {2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128, 160, 200}) b->Arg(n);
}

BENCHMARK(BM_SnakeRhs)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(200);
BENCHMARK(BM_SnakeAccelerations)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(200);
BENCHMARK(BM_SnakeAccelerationsAndFluidPower)->Arg(10);
BENCHMARK(BM_SnakeFluidPower)->Arg(10);
BENCHMARK(BM_NewtonEuler)->Arg(5)->Arg(10)->Arg(20);
BENCHMARK(BM_SnakeControl)->Arg(10);
BENCHMARK(BM_SnakeQuadrature)->ArgsProduct({{10}, {0, 1}})->ArgNames({"n", "hit"});
BENCHMARK(BM_RhsClosedForm)->Apply(crossover_ns);
BENCHMARK(BM_RhsArticulated)->Apply(crossover_ns);

}  // namespace

void register_benchmarks() {}  // the BENCHMARK()s above register themselves

}  // namespace eelab::bench
