// EXPERIMENTAL: where the non-RHS time of a BDF run goes, and what CVODES-level changes buy.
// A bare CVODES loop (same settings as sim/cvodes_integrator.cpp: BDF, dense DQ Jacobian,
// Newton, quadratures with error control, CV_ONE_STEP with a stop time, dense output read
// after every step) integrates the n = 10 snake to the end time of the reference run.
// Variants: the linear solver (SUNDIALS dense, eelab's LU of sim/cvodes_dense_lu.hpp = "hand",
// Eigen's PartialPivLU),
// quadrature error control and the maximum BDF order. The robot is the production SnakeSystem
// (<impl> = ref; the experimental fast RHS this was also run with is now SnakeModel itself).
//
//   BM_Simulate/ref                           eelab::simulate() for comparison (rate 0)
//   BM_Cvodes/ref/ls:<ls>/qerr:<0|1>/maxord:<q>

#include <benchmark/benchmark.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "sim/cvodes_dense_lu.hpp"
#include "sim/simulate.hpp"

namespace eelab::bench {
namespace {

// ---- the linear solver: SUNDIALS' dense, eelab's (sim/cvodes_dense_lu.hpp, the same LU with
// vectorisable loops; what make_cvodes_integrator uses), or Eigen's PartialPivLU ----

enum class Ls { sundials, hand, eigen };

struct LsContent {
  int n = 0;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

LsContent* content(SUNLinearSolver S) { return static_cast<LsContent*>(S->content); }

SUNLinearSolver make_eigen_ls(SUNContext ctx, int n) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  auto* c = new LsContent;
  c->n = n;
  c->lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
  S->content = c;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver) { return 0; };
  S->ops->setup = [](SUNLinearSolver S, SUNMatrix A) {
    LsContent* c = content(S);
    c->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), c->n, c->n));
    return 0;
  };
  S->ops->solve = [](SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    LsContent* c = content(S);
    const Eigen::Map<const Eigen::VectorXd> bv(N_VGetArrayPointer(b), c->n);
    Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), c->n);
    xv = c->lu.solve(bv);
    return 0;
  };
  S->ops->lastflag = [](SUNLinearSolver) -> sunindextype { return 0; };
  S->ops->free = [](SUNLinearSolver S) {
    delete content(S);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return 0;
  };
  return S;
}

SUNLinearSolver make_ls(Ls ls, N_Vector y, SUNMatrix A, SUNContext ctx, int n) {
  switch (ls) {
    case Ls::sundials: return SUNLinSol_Dense(y, A, ctx);
    case Ls::hand: return make_dense_lu_solver(ctx, n);
    case Ls::eigen: return make_eigen_ls(ctx, n);
  }
  return nullptr;
}

// ---- the bare CVODES loop ----

struct CvOptions {
  Ls ls = Ls::sundials;
  bool quad_errcon = true;
  int max_order = 5;
};

struct CvStats {
  long steps = 0, rhs = 0, lin_rhs = 0, jac = 0, setups = 0, newton_iters = 0;
  double energy = 0;
};

int f_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  return static_cast<RobotSystem*>(user)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
}
int f_quad(sunrealtype t, N_Vector y, N_Vector qdot, void* user) {
  return static_cast<RobotSystem*>(user)->quadrature_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(qdot)) ? 0
                                                                                                           : 1;
}

CvStats cvodes_run(RobotSystem& sys, double t_end, double tol, const CvOptions& o) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
  const int n = sys.state_size(), nq = sys.quadrature_size();
  N_Vector y = N_VNew_Serial(n, ctx), q = N_VNew_Serial(nq, ctx), dky = N_VNew_Serial(n, ctx),
           dkq = N_VNew_Serial(nq, ctx);
  sys.initial_state(N_VGetArrayPointer(y));
  N_VConst(0.0, q);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, f_rhs, 0.0, y);
  CVodeSetUserData(mem, &sys);
  CVodeSStolerances(mem, tol, tol);
  CVodeSetMaxNumSteps(mem, 20'000'000);
  CVodeSetMaxOrd(mem, o.max_order);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver LS = make_ls(o.ls, y, A, ctx, n);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeQuadInit(mem, f_quad, q);
  CVodeQuadSStolerances(mem, tol, tol);
  CVodeSetQuadErrCon(mem, o.quad_errcon ? SUNTRUE : SUNFALSE);
  CVodeSetStopTime(mem, t_end);
  double t = 0.0;
  while (t < t_end) {
    if (CVode(mem, t_end, y, &t, CV_ONE_STEP) < 0) throw std::runtime_error("CVode failed");
    CVodeGetDky(mem, t, 0, dky);  // as the driver: the state at the end of every step
    CVodeGetQuadDky(mem, t, 0, dkq);
  }
  CvStats s;
  CVodeGetNumSteps(mem, &s.steps);
  CVodeGetNumRhsEvals(mem, &s.rhs);
  CVodeGetNumLinRhsEvals(mem, &s.lin_rhs);
  CVodeGetNumJacEvals(mem, &s.jac);
  CVodeGetNumLinSolvSetups(mem, &s.setups);
  CVodeGetNumNonlinSolvIters(mem, &s.newton_iters);
  CVodeGetQuad(mem, &t, q);
  s.energy = N_VGetArrayPointer(q)[kEnergy];
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  for (N_Vector v : {y, q, dky, dkq}) N_VDestroy(v);
  SUNContext_Free(&ctx);
  return s;
}

enum class Impl { ref };

std::unique_ptr<RobotSystem> make_system(Impl, const RunSpec& spec) {
  return std::make_unique<SnakeSystem>(spec.snake);
}

constexpr double kTol = 1e-8;

double reference_end_time() {
  static const double t = simulate(snake_run_spec(SolverMethod::bdf, kTol, 0.0)).time_s;
  return t;
}

void bm_cvodes(benchmark::State& state, Impl impl, CvOptions o) {
  const RunSpec spec = snake_run_spec(SolverMethod::bdf, kTol, 0.0);
  const double t_end = reference_end_time();
  const double e_ref = simulate(spec).energy_j;
  CvStats s;
  {
    auto sys = make_system(impl, spec);
    s = cvodes_run(*sys, t_end, kTol, o);
  }
  for (auto _ : state) {
    auto sys = make_system(impl, spec);
    benchmark::DoNotOptimize(cvodes_run(*sys, t_end, kTol, o).steps);
  }
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs_evals"] = static_cast<double>(s.rhs + s.lin_rhs);
  state.counters["jac_evals"] = static_cast<double>(s.jac);
  state.counters["ls_setups"] = static_cast<double>(s.setups);
  state.counters["newton_iters"] = static_cast<double>(s.newton_iters);
  state.counters["d_energy_rel"] = std::abs(s.energy - e_ref) / std::abs(e_ref);
  state.counters["energy_j"] = s.energy;
}

void bm_simulate(benchmark::State& state, Impl impl) {
  const RunSpec spec = snake_run_spec(SolverMethod::bdf, kTol, 0.0);
  for (auto _ : state) {
    auto sys = make_system(impl, spec);
    RunResult r = simulate(*sys, spec.stop, spec.solver, spec.output);
    benchmark::DoNotOptimize(r.energy_j);
  }
}

void register_all() {
  using benchmark::RegisterBenchmark;
  const std::pair<Impl, const char*> impls[] = {{Impl::ref, "ref"}};
  const std::pair<Ls, const char*> solvers[] = {{Ls::sundials, "sundials"}, {Ls::hand, "hand"}, {Ls::eigen, "eigen"}};
  for (const auto& [impl, iname] : impls) {
    RegisterBenchmark((std::string("BM_Simulate/") + iname).c_str(), bm_simulate, impl)->Unit(benchmark::kMillisecond);
    auto add = [&](Ls ls, const char* lname, bool qerr, int maxord) {
      const std::string name = std::string("BM_Cvodes/") + iname + "/ls:" + lname + "/qerr:" + (qerr ? "1" : "0") +
                               "/maxord:" + std::to_string(maxord);
      RegisterBenchmark(name.c_str(), bm_cvodes, impl, CvOptions{ls, qerr, maxord})->Unit(benchmark::kMillisecond);
    };
    for (const auto& [ls, lname] : solvers) add(ls, lname, true, 5);
    add(Ls::sundials, "sundials", false, 5);
    add(Ls::sundials, "sundials", true, 3);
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
