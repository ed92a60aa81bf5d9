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
//   BM_Cvodes14/ref/<lever>/n:<links>          issue 14: one CVODES setting or the structured
//                                              Jacobian at a time on the production settings,
//                                              n = 5, 10, 20 (counters: steps, RHS, Newton, order)
//   BM_Erk14/<table>/tol:<t>/n:<links>         issue 14: is the snake stiff? explicit adaptive
//                                              Runge-Kutta (ARKODE ERKStep: dopri5, verner6 = Verner
//                                              6(5) 8 stages, fehlberg8 = Fehlberg 7(8) 13 stages;
//                                              odeint_rkf78 = Boost.Odeint's controlled Fehlberg 7(8))
//                                              with the quadratures appended to the state, to the
//                                              same end time; energy against the bdf 1e-10 run
//   BM_Imex14/order:<q>/tol:<t>/n:<links>      issue 14: ARKODE ARKStep, additive RK of order q with
//                                              the joint damping kd (φ̇* − φ̇) implicit: fI = f(kd) −
//                                              f(kd = 0) on the accelerations (2 RHS calls), fE =
//                                              f(kd = 0) and the quadratures; dense DQ Jacobian of fI
//   BM_Dirk14/order:<q>/tol:<t>/n:<links>      the same ARKStep fully implicit (ESDIRK of order q on
//                                              the states and the quadratures)

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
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
  // Issue 14 levers (0 / negative: the CVODES default).
  bool fused = false;           // N_VEnableFusedOps_Serial on y and q (CVODES then calls the fused ops)
  bool structured_jac = false;  // the snake's Jacobian: [[0 I],[∂f/∂q ∂f/∂q̇]], ∂f/∂p = 0, DQ over the rest
  double nlscoef = 0;           // CVodeSetNonlinConvCoef (default 0.1)
  long msbj = 0;                // CVodeSetJacEvalFrequency (default 51)
  long msbp = 0;                // CVodeSetLSetupFrequency (default 20)
  double dgmax = 0;             // CVodeSetDeltaGammaMaxLSetup (default 0.3)
  double h0 = 0;                // CVodeSetInitStep (default: CVODES's estimate)
};

// The structured difference-quotient Jacobian (issue 14): state [q (n+2); v (n+2)], q̇ = v, so the
// top block is [0 I]; the accelerations do not depend on the CM position p (columns n, n+1).
// The other columns as CVODES's cvLsDenseDQJac (same increments), so the matrix equals CVODES's
// up to the exact 0 / 1 of the top block; 2n+2 RHS calls instead of 2n+4.
struct JacUser {
  RobotSystem* sys = nullptr;
  void* mem = nullptr;
  int links = 0;
  N_Vector ewt = nullptr;
};

int structured_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector, N_Vector) {
  auto* u = static_cast<JacUser*>(user);
  const int ns = static_cast<int>(N_VGetLength(y)), n = u->links, half = n + 2;
  double h = 0;
  CVodeGetCurrentStep(u->mem, &h);
  CVodeGetErrWeights(u->mem, u->ewt);
  const double* ew = N_VGetArrayPointer(u->ewt);
  const double fnorm = N_VWrmsNorm(fy, u->ewt);
  const double uround = 2.220446049250313e-16, srur = std::sqrt(uround);
  const double min_inc = fnorm != 0 ? 1000.0 * std::abs(h) * uround * ns * fnorm : 1.0;
  double* yd = N_VGetArrayPointer(y);
  const double* f0 = N_VGetArrayPointer(fy);
  double* f1 = N_VGetArrayPointer(tmp1);
  SUNMatZero(J);
  for (int i = 0; i < half; ++i) SM_ELEMENT_D(J, i, half + i) = 1.0;
  for (int j = 0; j < ns; ++j) {
    if (j == n || j == n + 1) continue;  // p: ∂f/∂p = 0
    const double saved = yd[j];
    const double inc = std::max(srur * std::abs(saved), min_inc / ew[j]);
    yd[j] += inc;
    const int r = u->sys->rhs(t, yd, f1) ? 0 : 1;
    yd[j] = saved;
    if (r != 0) return 1;
    double* col = SM_COLUMN_D(J, j);
    const double inv = 1.0 / inc;
    for (int i = half; i < ns; ++i) col[i] = (f1[i] - f0[i]) * inv;
  }
  return 0;
}

struct CvStats {
  long steps = 0, rhs = 0, lin_rhs = 0, jac = 0, setups = 0, newton_iters = 0, err_fails = 0, quad_evals = 0;
  double energy = 0, mean_order = 0;
};

int f_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  return static_cast<JacUser*>(user)->sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
}
int f_quad(sunrealtype t, N_Vector y, N_Vector qdot, void* user) {
  return static_cast<JacUser*>(user)->sys->quadrature_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(qdot)) ? 0 : 1;
}

CvStats cvodes_run(RobotSystem& sys, double t_end, double tol, const CvOptions& o) {
  // (tol is rtol = atol of the state and the quadratures.)
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
  const int n = sys.state_size(), nq = sys.quadrature_size();
  N_Vector y = N_VNew_Serial(n, ctx), q = N_VNew_Serial(nq, ctx), dky = N_VNew_Serial(n, ctx),
           dkq = N_VNew_Serial(nq, ctx);
  sys.initial_state(N_VGetArrayPointer(y));
  N_VConst(0.0, q);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, f_rhs, 0.0, y);
  CVodeSStolerances(mem, tol, tol);
  CVodeSetMaxNumSteps(mem, 20'000'000);
  CVodeSetMaxOrd(mem, o.max_order);
  if (o.fused) {
    N_VEnableFusedOps_Serial(y, SUNTRUE);
    N_VEnableFusedOps_Serial(q, SUNTRUE);
  }
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver LS = make_ls(o.ls, y, A, ctx, n);
  CVodeSetLinearSolver(mem, LS, A);
  JacUser ju{&sys, mem, (n - 4) / 2, N_VClone(y)};
  CVodeSetUserData(mem, &ju);
  if (o.structured_jac) CVodeSetJacFn(mem, structured_jac);
  if (o.nlscoef > 0) CVodeSetNonlinConvCoef(mem, o.nlscoef);
  if (o.msbj > 0) CVodeSetJacEvalFrequency(mem, o.msbj);
  if (o.msbp > 0) CVodeSetLSetupFrequency(mem, o.msbp);
  if (o.dgmax > 0) CVodeSetDeltaGammaMaxLSetup(mem, o.dgmax);
  if (o.h0 > 0) CVodeSetInitStep(mem, o.h0);
  CVodeQuadInit(mem, f_quad, q);
  CVodeQuadSStolerances(mem, tol, tol);
  CVodeSetQuadErrCon(mem, o.quad_errcon ? SUNTRUE : SUNFALSE);
  CVodeSetStopTime(mem, t_end);
  double t = 0.0;
  long order_sum = 0;
  while (t < t_end) {
    if (CVode(mem, t_end, y, &t, CV_ONE_STEP) < 0) throw std::runtime_error("CVode failed");
    int k = 0;
    CVodeGetLastOrder(mem, &k);
    order_sum += k;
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
  CVodeGetNumErrTestFails(mem, &s.err_fails);
  CVodeGetQuadNumRhsEvals(mem, &s.quad_evals);
  s.mean_order = static_cast<double>(order_sum) / static_cast<double>(s.steps);
  CVodeGetQuad(mem, &t, q);
  s.energy = N_VGetArrayPointer(q)[kEnergy];
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  for (N_Vector v : {y, q, dky, dkq}) N_VDestroy(v);
  if (ju.ewt) N_VDestroy(ju.ewt);
  SUNContext_Free(&ctx);
  return s;
}

// ---- the explicit loops (issue 14, step 1: is the problem stiff at these settings?) ----

struct ErkStats {
  long steps = 0, rhs = 0, err_fails = 0;
  double energy = 0;
};

struct ErkUser {
  RobotSystem* sys = nullptr;
  int n = 0;
};

int f_all(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ErkUser*>(user);
  const double* yd = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  return u->sys->rhs(t, yd, d) && u->sys->quadrature_rhs(t, yd, d + u->n) ? 0 : 1;
}

// table < 0: Boost.Odeint's controlled runge_kutta_fehlberg78 (no dense output; step counts only).
ErkStats erk_run(RobotSystem& sys, double t_end, double tol, int table) {
  const int n = sys.state_size(), nq = sys.quadrature_size();
  ErkStats s;
  if (table < 0) {
    namespace odeint = boost::numeric::odeint;
    std::vector<double> x(static_cast<std::size_t>(n + nq), 0.0);
    sys.initial_state(x.data());
    auto rhs = [&](const std::vector<double>& y, std::vector<double>& dy, double t) {
      ++s.rhs;
      if (!sys.rhs(t, y.data(), dy.data()) || !sys.quadrature_rhs(t, y.data(), dy.data() + n))
        throw std::runtime_error("rhs failed");
    };
    s.steps = static_cast<long>(odeint::integrate_adaptive(
        odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<std::vector<double>>()), rhs, x, 0.0, t_end,
        1e-4));
    s.energy = x[static_cast<std::size_t>(n + kEnergy)];
    return s;
  }
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
  N_Vector y = N_VNew_Serial(n + nq, ctx), dky = N_VNew_Serial(n + nq, ctx);
  N_VEnableFusedOps_Serial(y, SUNTRUE);
  N_VConst(0.0, y);
  sys.initial_state(N_VGetArrayPointer(y));
  ErkUser u{&sys, n};
  void* mem = ERKStepCreate(f_all, 0.0, y, ctx);
  ERKStepSetUserData(mem, &u);
  ERKStepSStolerances(mem, tol, tol);
  ERKStepSetTableNum(mem, static_cast<ARKODE_ERKTableID>(table));
  ERKStepSetMaxNumSteps(mem, 20'000'000);
  // At the stability limit the default 7 consecutive error-test failures end the run (it did,
  // at t = 0.4-0.7 s for verner6 / fehlberg8 at 1e-8).
  ERKStepSetMaxErrTestFails(mem, 1000);
  ERKStepSetStopTime(mem, t_end);
  double t = 0.0;
  while (t < t_end) {
    if (ERKStepEvolve(mem, t_end, y, &t, ARK_ONE_STEP) < 0) throw std::runtime_error("ERKStepEvolve failed");
    ERKStepGetDky(mem, t, 0, dky);  // as the driver: the dense output read after every step
  }
  ERKStepGetNumSteps(mem, &s.steps);
  ERKStepGetNumRhsEvals(mem, &s.rhs);
  ERKStepGetNumErrTestFails(mem, &s.err_fails);
  s.energy = N_VGetArrayPointer(y)[n + kEnergy];
  ERKStepFree(&mem);
  N_VDestroy(y);
  N_VDestroy(dky);
  SUNContext_Free(&ctx);
  return s;
}

// ARKStep IMEX: the kd term of the joint controller implicit (it sets the explicit methods' step:
// rk45's steps are proportional to kd). rhs counts model evaluations (fI costs two).
struct ImexUser {
  RobotSystem* full = nullptr;  // kd as specified
  RobotSystem* nokd = nullptr;  // kd = 0
  int n = 0, half = 0;
  std::vector<double> tmp;
  long rhs = 0;
};

int f_explicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ImexUser*>(user);
  const double* yd = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  u->rhs += 1;
  return u->nokd->rhs(t, yd, d) && u->full->quadrature_rhs(t, yd, d + u->n) ? 0 : 1;
}

int f_implicit(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ImexUser*>(user);
  const double* yd = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  u->rhs += 2;
  if (!u->full->rhs(t, yd, d) || !u->nokd->rhs(t, yd, u->tmp.data())) return 1;
  const int nq = static_cast<int>(N_VGetLength(y)) - u->n;
  for (int i = 0; i < u->half; ++i) d[i] = 0.0;
  for (int i = u->half; i < u->n; ++i) d[i] -= u->tmp[static_cast<std::size_t>(i)];
  for (int i = 0; i < nq; ++i) d[u->n + i] = 0.0;
  return 0;
}

struct ImexStats {
  long steps = 0, rhs = 0, err_fails = 0, newton_iters = 0, jac = 0;
  double energy = 0;
};

// Everything implicit (fI = f and the quadratures, no explicit part): ARKODE's ESDIRK methods.
int f_dirk(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ImexUser*>(user);
  const double* yd = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  u->rhs += 1;
  return u->full->rhs(t, yd, d) && u->full->quadrature_rhs(t, yd, d + u->n) ? 0 : 1;
}

// The same with the quadratures as the explicit part (outside the Newton system, as in CVODES).
int f_quad_only(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ImexUser*>(user);
  const double* yd = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  for (int i = 0; i < u->n; ++i) d[i] = 0.0;
  return u->full->quadrature_rhs(t, yd, d + u->n) ? 0 : 1;  // cached after rhs() at the same (t, x)
}
int f_state_only(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<ImexUser*>(user);
  double* d = N_VGetArrayPointer(ydot);
  u->rhs += 1;
  if (!u->full->rhs(t, N_VGetArrayPointer(y), d)) return 1;
  for (long i = u->n; i < N_VGetLength(y); ++i) d[i] = 0.0;
  return 0;
}

// dirk: 0 IMEX (kd implicit), 1 fully implicit, 2 states implicit and quadratures explicit with
// ARKODE's maximum-order stage predictor and eelab's LU.
ImexStats imex_run(RobotSystem& full, RobotSystem& nokd, double t_end, double tol, int order, int dirk = 0) {
  const int n = full.state_size(), nq = full.quadrature_size();
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
  N_Vector y = N_VNew_Serial(n + nq, ctx), dky = N_VNew_Serial(n + nq, ctx);
  N_VEnableFusedOps_Serial(y, SUNTRUE);
  N_VConst(0.0, y);
  full.initial_state(N_VGetArrayPointer(y));
  ImexUser u{&full, &nokd, n, n / 2, std::vector<double>(static_cast<std::size_t>(n)), 0};
  void* mem = dirk == 1   ? ARKStepCreate(nullptr, f_dirk, 0.0, y, ctx)
              : dirk == 2 ? ARKStepCreate(f_quad_only, f_state_only, 0.0, y, ctx)
                          : ARKStepCreate(f_explicit, f_implicit, 0.0, y, ctx);
  if (dirk == 2) ARKStepSetPredictorMethod(mem, 1);
  ARKStepSetUserData(mem, &u);
  ARKStepSStolerances(mem, tol, tol);
  ARKStepSetOrder(mem, order);
  ARKStepSetMaxNumSteps(mem, 20'000'000);
  ARKStepSetMaxErrTestFails(mem, 1000);
  SUNMatrix A = SUNDenseMatrix(n + nq, n + nq, ctx);
  // dirk 2: eelab's LU (sim/cvodes_dense_lu.hpp; SUNDIALS' denseGETRS was 42 % of the run).
  SUNLinearSolver LS = dirk == 2 ? make_dense_lu_solver(ctx, n + nq) : SUNLinSol_Dense(y, A, ctx);
  ARKStepSetLinearSolver(mem, LS, A);
  ARKStepSetStopTime(mem, t_end);
  double t = 0.0;
  while (t < t_end) {
    if (ARKStepEvolve(mem, t_end, y, &t, ARK_ONE_STEP) < 0) throw std::runtime_error("ARKStepEvolve failed");
    ARKStepGetDky(mem, t, 0, dky);
  }
  ImexStats s;
  ARKStepGetNumSteps(mem, &s.steps);
  ARKStepGetNumErrTestFails(mem, &s.err_fails);
  ARKStepGetNumNonlinSolvIters(mem, &s.newton_iters);
  ARKStepGetNumJacEvals(mem, &s.jac);
  s.rhs = u.rhs;
  s.energy = N_VGetArrayPointer(y)[n + kEnergy];
  ARKStepFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(dky);
  SUNContext_Free(&ctx);
  return s;
}

enum class Impl { ref };

std::unique_ptr<RobotSystem> make_system(Impl, const RunSpec& spec) {
  return std::make_unique<SnakeSystem>(spec.snake);
}

constexpr double kTol = 1e-8;

RunSpec spec_of(int links) {
  RunSpec spec = snake_run_spec(SolverMethod::bdf, kTol, 0.0);
  spec.snake = snake_spec(links);
  return spec;
}

void bm_cvodes(benchmark::State& state, Impl impl, CvOptions o, int links) {
  const RunSpec spec = spec_of(links);
  const RunResult ref = simulate(spec);
  const double t_end = ref.time_s, e_ref = ref.energy_j;
  // The accuracy criterion of issue 14: the energy at the same end time against a 1e-10 run.
  CvStats fine;
  {
    auto sys = make_system(impl, spec);
    CvOptions o10;
    o10.ls = Ls::hand;
    fine = cvodes_run(*sys, t_end, 1e-10, o10);
  }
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
  state.counters["err_fails"] = static_cast<double>(s.err_fails);
  state.counters["quad_evals"] = static_cast<double>(s.quad_evals);
  state.counters["mean_order"] = s.mean_order;
  state.counters["d_energy_rel"] = std::abs(s.energy - e_ref) / std::abs(e_ref);
  state.counters["energy_j"] = s.energy;
  state.counters["d_energy_1e10"] = std::abs(s.energy - fine.energy);  // J, same t_end
}

void bm_erk(benchmark::State& state, int table, double tol, int links) {
  const RunSpec spec = spec_of(links);
  const double t_end = simulate(spec).time_s;
  CvStats fine;
  {
    auto sys = make_system(Impl::ref, spec);
    CvOptions o10;
    o10.ls = Ls::hand;
    fine = cvodes_run(*sys, t_end, 1e-10, o10);
  }
  ErkStats s;
  {
    auto sys = make_system(Impl::ref, spec);
    s = erk_run(*sys, t_end, tol, table);
  }
  for (auto _ : state) {
    auto sys = make_system(Impl::ref, spec);
    benchmark::DoNotOptimize(erk_run(*sys, t_end, tol, table).steps);
  }
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs_evals"] = static_cast<double>(s.rhs);
  state.counters["err_fails"] = static_cast<double>(s.err_fails);
  state.counters["energy_j"] = s.energy;
  state.counters["d_energy_1e10"] = std::abs(s.energy - fine.energy);                    // J, same t_end
  state.counters["d_energy_1e10_rel"] = std::abs(s.energy - fine.energy) / fine.energy;  // the criterion, 1e-7
}

void bm_imex(benchmark::State& state, int order, double tol, int links, int dirk) {
  const RunSpec spec = spec_of(links);
  const double t_end = simulate(spec).time_s;
  CvOptions o10;
  o10.ls = Ls::hand;
  const double e_fine = cvodes_run(*make_system(Impl::ref, spec), t_end, 1e-10, o10).energy;
  RunSpec spec0 = spec;
  spec0.snake.kd = 0.0;
  auto run = [&] {
    auto full = make_system(Impl::ref, spec);
    auto nokd = make_system(Impl::ref, spec0);
    return imex_run(*full, *nokd, t_end, tol, order, dirk);
  };
  const ImexStats s = run();
  for (auto _ : state) benchmark::DoNotOptimize(run().steps);
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs_evals"] = static_cast<double>(s.rhs);
  state.counters["err_fails"] = static_cast<double>(s.err_fails);
  state.counters["newton_iters"] = static_cast<double>(s.newton_iters);
  state.counters["jac_evals"] = static_cast<double>(s.jac);
  state.counters["d_energy_1e10_rel"] = std::abs(s.energy - e_fine) / e_fine;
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
  for (const auto& impl_name : impls) {
    // (no structured binding: clang 14 refuses lambda captures of one)
    const Impl impl = impl_name.first;
    const char* const iname = impl_name.second;
    RegisterBenchmark((std::string("BM_Simulate/") + iname).c_str(), bm_simulate, impl)->Unit(benchmark::kMillisecond);
    auto add = [&](Ls ls, const char* lname, bool qerr, int maxord) {
      const std::string name = std::string("BM_Cvodes/") + iname + "/ls:" + lname + "/qerr:" + (qerr ? "1" : "0") +
                               "/maxord:" + std::to_string(maxord);
      RegisterBenchmark(name.c_str(), bm_cvodes, impl, CvOptions{ls, qerr, maxord}, 10)->Unit(benchmark::kMillisecond);
    };
    for (const auto& [ls, lname] : solvers) add(ls, lname, true, 5);
    add(Ls::sundials, "sundials", false, 5);
    add(Ls::sundials, "sundials", true, 3);
    // Issue 14 levers, each alone on top of the production settings (eelab's LU, quadrature
    // error control, order 5): BM_Cvodes14/ref/<lever>.
    // d_energy_rel is against eelab::simulate of the same n (the production settings).
    auto lever = [&](const char* name, CvOptions o) {
      for (int links : {5, 10, 20})
        RegisterBenchmark((std::string("BM_Cvodes14/") + iname + "/" + name + "/n:" + std::to_string(links)).c_str(),
                          bm_cvodes, impl, o, links)
            ->Unit(benchmark::kMillisecond);
    };
    const CvOptions base{Ls::hand, true, 5};
    lever("base", base);
    auto with = [&](auto set) {
      CvOptions o = base;
      set(o);
      return o;
    };
    lever("fused", with([](CvOptions& o) { o.fused = true; }));
    lever("structured_jac", with([](CvOptions& o) { o.structured_jac = true; }));
    lever("nlscoef:0.3", with([](CvOptions& o) { o.nlscoef = 0.3; }));
    lever("nlscoef:0.03", with([](CvOptions& o) { o.nlscoef = 0.03; }));
    lever("msbj:200", with([](CvOptions& o) { o.msbj = 200; }));
    lever("msbj:10", with([](CvOptions& o) { o.msbj = 10; }));
    lever("msbp:5", with([](CvOptions& o) { o.msbp = 5; }));
    lever("msbp:50", with([](CvOptions& o) { o.msbp = 50; }));
    lever("dgmax:0.05", with([](CvOptions& o) { o.dgmax = 0.05; }));
    lever("dgmax:1", with([](CvOptions& o) { o.dgmax = 1.0; }));
    lever("h0:1e-4", with([](CvOptions& o) { o.h0 = 1e-4; }));
    lever("maxord:4", with([](CvOptions& o) { o.max_order = 4; }));
    lever("qerr:0", with([](CvOptions& o) { o.quad_errcon = false; }));
    lever("nlscoef:0.01", with([](CvOptions& o) { o.nlscoef = 0.01; }));
    lever("nlscoef:0.03+maxord:4", with([](CvOptions& o) {
            o.nlscoef = 0.03;
            o.max_order = 4;
          }));
    lever("nlscoef:0.03+msbp:5", with([](CvOptions& o) {
            o.nlscoef = 0.03;
            o.msbp = 5;
          }));
    lever("nlscoef:0.03+msbp:5+fused", with([](CvOptions& o) {
            o.nlscoef = 0.03;
            o.msbp = 5;
            o.fused = true;
          }));
  }
  const std::pair<int, const char*> tables[] = {{ARKODE_DORMAND_PRINCE_7_4_5, "dopri5"},
                                                {ARKODE_VERNER_8_5_6, "verner6"},
                                                {ARKODE_FEHLBERG_13_7_8, "fehlberg8"},
                                                {-1, "odeint_rkf78"}};
  for (const auto& table : tables)
    for (const char* tol : {"1e-6", "1e-8"})
      for (int links : {5, 10, 20})
        RegisterBenchmark(
            (std::string("BM_Erk14/") + table.second + "/tol:" + tol + "/n:" + std::to_string(links)).c_str(), bm_erk,
            table.first, std::stod(tol), links)
            ->Unit(benchmark::kMillisecond);
  for (int order : {4, 5})
    for (const char* tol : {"1e-6", "1e-8"})
      for (int links : {5, 10, 20})
        RegisterBenchmark(
            (std::string("BM_Imex14/order:") + std::to_string(order) + "/tol:" + tol + "/n:" + std::to_string(links))
                .c_str(),
            bm_imex, order, std::stod(tol), links, 0)
            ->Unit(benchmark::kMillisecond);
  for (int order : {4, 5})
    for (const char* tol : {"1e-6", "1e-8"})
      for (int links : {5, 10, 20})
        RegisterBenchmark(
            (std::string("BM_Dirk14/order:") + std::to_string(order) + "/tol:" + tol + "/n:" + std::to_string(links))
                .c_str(),
            bm_imex, order, std::stod(tol), links, 1)
            ->Unit(benchmark::kMillisecond);
  for (const char* tol : {"1e-6", "1e-7"})
    for (int links : {5, 10, 20})
      RegisterBenchmark((std::string("BM_Dirk14/order:5/quad:explicit/predictor:1/ls:hand/tol:") + tol +
                         "/n:" + std::to_string(links))
                            .c_str(),
                        bm_imex, 5, std::stod(tol), links, 2)
          ->Unit(benchmark::kMillisecond);
}

}  // namespace

void register_benchmarks() { register_all(); }

}  // namespace eelab::bench
