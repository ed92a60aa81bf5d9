// Experiment: how to factorise the snake's mass matrix M_θ (the O(n³) step left in
// SnakeModel::accelerations), measured on the M_θ of the benchmark state (bench::snake_state), so
// that the choice in models/snake_model.cpp (hand-written Cholesky up to
// SnakeModel::kSmallCholesky = 32 links, Eigen's blocked LLT above) can be re-checked:
//
//   BM_MassSolve/hand/n        snake_cholesky_solve (copy of the lower triangle + factor + solves)
//   BM_MassSolve/eigen_llt/n   Eigen::LLT<MatrixXd>::compute + solve
//   BM_MassSolve/lu/n          Eigen::PartialPivLU<MatrixXd>::compute + solve (the factorisation
//                              the closed form used before; M_θ is symmetric positive definite)
//
// Counter rel_diff: max |x − x_llt| / max |x_llt| of the variant against Eigen's LLT.
// (The earlier experiment here, FastSnake of bench/snake_fast.hpp, is now SnakeModel itself;
// docs/benchmarks.md keeps its figures.)

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"

namespace eelab::bench {
namespace {

enum class Solver { hand, eigen_llt, lu };

// M_θ and the right-hand side of the benchmark state. SnakeModel leaves in ws.mtheta the lower
// triangle of M_θ (n > kSmallCholesky: Eigen's LLT works on its own copy) or its Cholesky factor
// with the diagonal inverted (n ≤ kSmallCholesky, snake_cholesky_solve in place); rebuild M_θ.
struct MassProblem {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  explicit MassProblem(int n) {
    SnakeSystem sys(snake_spec(n));
    const std::vector<double> xv = snake_state(sys);
    const Eigen::Map<const Eigen::VectorXd> x(xv.data(), xv.size());
    const Eigen::VectorXd u = sys.control(kRhsTime, xv.data());
    SnakeWorkspace ws(n);
    Eigen::VectorXd acc(n + 2);
    sys.model().accelerations(x, u, ws, acc);
    Eigen::MatrixXd L = ws.mtheta.triangularView<Eigen::Lower>();
    if (n <= SnakeModel::kSmallCholesky) {
      L.diagonal() = L.diagonal().cwiseInverse();
      M = L * L.transpose();
    } else {
      M = L.selfadjointView<Eigen::Lower>();
    }
    b = ws.rhs.matrix();
  }
};

void mass_solve(benchmark::State& state, Solver solver, int n) {
  const MassProblem p(n);
  const Eigen::VectorXd x_ref = p.M.llt().solve(p.b);
  Eigen::MatrixXd work(n, n);
  Eigen::VectorXd x(n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  auto run = [&] {
    switch (solver) {
      case Solver::hand:
        work = p.M;
        snake_cholesky_solve(n, work.data(), p.b.data(), x.data());
        break;
      case Solver::eigen_llt:
        llt.compute(p.M);
        x = llt.solve(p.b);
        break;
      case Solver::lu:
        lu.compute(p.M);
        x = lu.solve(p.b);
        break;
    }
  };
  run();
  state.counters["rel_diff"] = (x - x_ref).cwiseAbs().maxCoeff() / x_ref.cwiseAbs().maxCoeff();
  for (auto _ : state) {
    run();
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = n;
}

void register_all() {
  const std::pair<Solver, const char*> solvers[] = {
      {Solver::hand, "hand"}, {Solver::eigen_llt, "eigen_llt"}, {Solver::lu, "lu"}};
  for (int n : {5, 10, 20, 32, 33, 50, 200})
    for (const auto& [solver, name] : solvers)
      benchmark::RegisterBenchmark((std::string("BM_MassSolve/") + name + "/" + std::to_string(n)).c_str(), mass_solve,
                                   solver, n);
}

}  // namespace

void register_benchmarks() { register_all(); }

}  // namespace eelab::bench
