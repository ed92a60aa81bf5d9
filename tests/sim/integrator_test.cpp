// Tests of sim/integrator (CVODES bdf/adams, Boost.Odeint rk45, radau) on problems with analytic solutions:
// a harmonic oscillator with two quadratures, a stiff linear relaxation, and a system whose
// right-hand side fails. Integrators know nothing of physics, so neither do these tests.

#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sim/cvodes_dense_lu.hpp"
#include "sim/integrator.hpp"

namespace eelab {
namespace {

// y1' = y2, y2' = −y1, y(0) = (1, 0): y = (cos t, −sin t); quadratures q0' = y1², q1' = y1 y2:
// q0 = t/2 + sin(2t)/4, q1 = −sin²(t)/2.
class Oscillator final : public OdeSystem {
 public:
  int state_size() const override { return 2; }
  int quadrature_size() const override { return 2; }
  bool rhs(double, const double* x, double* xdot) override {
    ++rhs_calls;
    xdot[0] = x[1];
    xdot[1] = -x[0];
    return true;
  }
  bool quadrature_rhs(double, const double* x, double* qdot) override {
    qdot[0] = x[0] * x[0];
    qdot[1] = x[0] * x[1];
    return true;
  }
  static void exact(double t, double* x, double* q) {
    x[0] = std::cos(t);
    x[1] = -std::sin(t);
    q[0] = 0.5 * t + 0.25 * std::sin(2 * t);
    q[1] = -0.5 * std::sin(t) * std::sin(t);
  }
  long rhs_calls = 0;
};

// Stiff: y' = −k (y − cos t), y(0) = 1, k = 1000: y = (k² cos t + k sin t)/(k² + 1) + e^{−kt}/(k² + 1).
class StiffRelaxation final : public OdeSystem {
 public:
  static constexpr double k = 1000.0;
  int state_size() const override { return 1; }
  int quadrature_size() const override { return 0; }
  bool rhs(double t, const double* x, double* xdot) override {
    xdot[0] = -k * (x[0] - std::cos(t));
    return true;
  }
  bool quadrature_rhs(double, const double*, double*) override { return true; }
  static double exact(double t) {
    return (k * k * std::cos(t) + k * std::sin(t)) / (k * k + 1) + std::exp(-k * t) / (k * k + 1);
  }
};

// y' = y until t = 0.5, then the right-hand side reports failure (returns false, NaN output).
class FailingSystem final : public OdeSystem {
 public:
  int state_size() const override { return 1; }
  int quadrature_size() const override { return 1; }
  bool rhs(double t, const double* x, double* xdot) override {
    if (t > 0.5) {
      xdot[0] = std::nan("");
      return false;
    }
    xdot[0] = x[0];
    return true;
  }
  bool quadrature_rhs(double, const double* x, double* qdot) override {
    qdot[0] = x[0];
    return true;
  }
};

SolverSettings settings_for(SolverMethod m, double tol) {
  SolverSettings s;
  s.method = m;
  s.rtol = s.atol = tol;
  return s;
}

class IntegratorMethod : public ::testing::TestWithParam<SolverMethod> {};

TEST_P(IntegratorMethod, OscillatorStepsAndDenseOutputMatchTheAnalyticSolution) {
  // Accuracy at rtol = atol = 1e-10 over ~1.6 periods (t ≤ 10): the global error of these methods
  // is a small multiple of the tolerance; tolerance 1e-7 on states and quadratures of order 1.
  // Dense output is checked at 5 interior points of every step (events and samples use it).
  Oscillator sys;
  auto integ = make_integrator(sys, settings_for(GetParam(), 1e-10));
  ASSERT_NE(integ, nullptr);
  const double x0[2] = {1.0, 0.0}, q0[2] = {0.0, 0.0};
  integ->reset(0.0, x0, q0);
  double x[2], q[2], xe[2], qe[2], worst = 0.0;
  long steps = 0;
  while (integ->t() < 10.0) {
    ASSERT_TRUE(integ->step(10.0)) << integ->error();
    ++steps;
    const double ta = integ->t_prev(), tb = integ->t();
    ASSERT_LT(ta, tb);
    for (int k = 0; k <= 5; ++k) {
      const double t = ta + (tb - ta) * k / 5.0;
      integ->interpolate(t, x, q);
      Oscillator::exact(t, xe, qe);
      for (int i = 0; i < 2; ++i) worst = std::max({worst, std::abs(x[i] - xe[i]), std::abs(q[i] - qe[i])});
    }
  }
  EXPECT_LT(worst, 1e-7) << to_string(GetParam());
  const SolverStats st = integ->stats();
  EXPECT_EQ(st.steps, steps);
  EXPECT_GE(st.rhs_evals, st.steps);
  EXPECT_TRUE(integ->error().empty());
}

TEST_P(IntegratorMethod, InterpolationBeforeTheFirstStepGivesTheInitialState) {
  // Samples are taken at t = 0 before any step. (This used to crash for rk45: odeint's dense
  // output has no interpolant before its first step.) Exact: the initial values are returned.
  Oscillator sys;
  auto integ = make_integrator(sys, settings_for(GetParam(), 1e-8));
  const double x0[2] = {0.3, -0.7}, q0[2] = {1.5, 2.5};
  integ->reset(0.0, x0, q0);
  double x[2], q[2];
  integ->interpolate(0.0, x, q);
  EXPECT_EQ(x[0], 0.3);
  EXPECT_EQ(x[1], -0.7);
  EXPECT_EQ(q[0], 1.5);
  EXPECT_EQ(q[1], 2.5);
}

TEST_P(IntegratorMethod, ResetRestartsFromScratch) {
  // Two runs from the same reset are identical (no state carried over between runs), and a reset
  // to other initial values interpolates those at t0, not the previous run's.
  Oscillator sys;
  auto integ = make_integrator(sys, settings_for(GetParam(), 1e-9));
  const double x0[2] = {1.0, 0.0}, q0[2] = {0.0, 0.0};
  double first[2], fq[2], second[2], sq[2];
  for (int run = 0; run < 2; ++run) {
    integ->reset(0.0, x0, q0);
    while (integ->t() < 3.0) ASSERT_TRUE(integ->step(3.0));
    integ->interpolate(2.5, run == 0 ? first : second, run == 0 ? fq : sq);
  }
  EXPECT_EQ(first[0], second[0]);
  EXPECT_EQ(first[1], second[1]);
  EXPECT_EQ(fq[0], sq[0]);
  const double x1[2] = {-2.0, 1.0}, q1[2] = {3.0, 4.0};
  integ->reset(5.0, x1, q1);
  double x[2], q[2];
  integ->interpolate(5.0, x, q);
  EXPECT_EQ(x[0], -2.0);
  EXPECT_EQ(q[1], 4.0);
}

TEST_P(IntegratorMethod, StopTimeIsCoveredByTheLastStep) {
  // Every method's last step covers t_stop (t_prev < t_stop ≤ t), so the driver can read the state
  // at t_stop; CVODES ends exactly on t_stop and never passes it, rk45 may overshoot (documented
  // in integrator.hpp). The state at t_stop matches the exact solution (tolerance as above).
  Oscillator sys;
  auto integ = make_integrator(sys, settings_for(GetParam(), 1e-10));
  const double x0[2] = {1.0, 0.0}, q0[2] = {0.0, 0.0};
  integ->reset(0.0, x0, q0);
  const double t_stop = 2.345;
  const bool cvodes = GetParam() != SolverMethod::rk45;  // and radau: it ends on t_stop too
  while (integ->t() < t_stop) {
    ASSERT_TRUE(integ->step(t_stop));
    if (cvodes) {
      EXPECT_LE(integ->t(), t_stop);
    }
  }
  EXPECT_LE(integ->t_prev(), t_stop);
  if (cvodes) {
    EXPECT_EQ(integ->t(), t_stop);
  }
  EXPECT_FALSE(integ->step(t_stop));  // no step from t ≥ t_stop
  double x[2], q[2], xe[2], qe[2];
  integ->interpolate(t_stop, x, q);
  Oscillator::exact(t_stop, xe, qe);
  EXPECT_NEAR(x[0], xe[0], 1e-7);
  EXPECT_NEAR(q[0], qe[0], 1e-7);
}

TEST_P(IntegratorMethod, MaxStepIsHonoured) {
  // SolverSettings::max_step_s bounds every step (relative slack 1e-12 for rounding of t).
  Oscillator sys;
  SolverSettings s = settings_for(GetParam(), 1e-6);
  s.max_step_s = 0.05;
  auto integ = make_integrator(sys, s);
  const double x0[2] = {1.0, 0.0}, q0[2] = {0.0, 0.0};
  integ->reset(0.0, x0, q0);
  while (integ->t() < 2.0) {
    ASSERT_TRUE(integ->step(2.0));
    EXPECT_LE(integ->t() - integ->t_prev(), 0.05 * (1 + 1e-12));
  }
  EXPECT_GE(integ->stats().steps, 40);  // 2 s / 0.05 s
}

TEST_P(IntegratorMethod, MaxStepsStopsTheIntegration) {
  // SolverSettings::max_steps is a budget for the whole integration: step number max_steps + 1
  // fails with a message. (For CVODES this had no effect before: CVodeSetMaxNumSteps counts per
  // CVode call, and every call takes one step.)
  Oscillator sys;
  SolverSettings s = settings_for(GetParam(), 1e-10);
  s.max_steps = 25;
  auto integ = make_integrator(sys, s);
  const double x0[2] = {1.0, 0.0}, q0[2] = {0.0, 0.0};
  integ->reset(0.0, x0, q0);
  long ok = 0;
  while (integ->step(100.0) && ok < 1000) ++ok;
  EXPECT_EQ(ok, 25);
  EXPECT_FALSE(integ->error().empty());
  EXPECT_LT(integ->t(), 100.0);
}

TEST_P(IntegratorMethod, FailingRightHandSideIsReported) {
  // A right-hand side that fails (returns false / NaN) for every t > 0.5 must not go unnoticed:
  // CVODES gives up with a message after a few dozen steps (before the fix in
  // cvodes_integrator.cpp it crept towards t = 0.5 with zero-length steps until max_steps, 2e7);
  // rk45 turns the failure into NaN derivatives, so either the step fails or the state it produces
  // is not finite (the driver's divergence check catches that).
  FailingSystem sys;
  auto integ = make_integrator(sys, settings_for(GetParam(), 1e-8));
  const double x0[1] = {1.0}, q0[1] = {0.0};
  integ->reset(0.0, x0, q0);
  bool failed = false, nonfinite = false;
  for (int k = 0; k < 1000 && !failed && !nonfinite; ++k) {
    if (!integ->step(10.0)) {
      failed = true;
      break;
    }
    double x[1], q[1];
    integ->interpolate(integ->t(), x, q);
    nonfinite = !std::isfinite(x[0]) || !std::isfinite(q[0]);
  }
  if (GetParam() != SolverMethod::rk45) {
    EXPECT_TRUE(failed);
    EXPECT_FALSE(integ->error().empty());
  } else {
    EXPECT_TRUE(failed || nonfinite);
  }
  EXPECT_LT(integ->t_prev(), 0.5 + 1e-9);  // nothing was accepted beyond the failure
}

INSTANTIATE_TEST_SUITE_P(Sim, IntegratorMethod,
                         ::testing::Values(SolverMethod::bdf, SolverMethod::adams, SolverMethod::rk45,
                                           SolverMethod::radau),
                         [](const ::testing::TestParamInfo<SolverMethod>& i) {
                           return std::string(to_string(i.param));
                         });

TEST(Integrator, BdfHandlesStiffnessThatLimitsRk45) {
  // y' = −1000 (y − cos t) over 10 s: the solution is smooth after 5 ms, but an explicit method is
  // stability-limited (Dormand-Prince: |h λ| ≲ 3.3, i.e. h ≲ 3.3 ms, ≥ 3000 steps) while BDF
  // follows the smooth solution with far fewer steps. Both are accurate (tolerance 1e-5 at rtol 1e-6).
  StiffRelaxation sys;
  long steps[2] = {0, 0};
  int k = 0;
  for (auto m : {SolverMethod::bdf, SolverMethod::rk45}) {
    auto integ = make_integrator(sys, settings_for(m, 1e-6));
    const double x0[1] = {1.0};
    integ->reset(0.0, x0, nullptr);
    while (integ->t() < 10.0) ASSERT_TRUE(integ->step(10.0)) << integ->error();
    double x[1];
    integ->interpolate(10.0, x, nullptr);
    EXPECT_NEAR(x[0], StiffRelaxation::exact(10.0), 1e-5) << to_string(m);
    steps[k++] = integ->stats().steps;
  }
  EXPECT_GE(steps[1], 2500);  // rk45, bounded below by its stability region
  EXPECT_LT(steps[0], 1000);  // bdf
}

TEST(Integrator, MethodNames) {
  EXPECT_STREQ(to_string(SolverMethod::bdf), "bdf");
  EXPECT_STREQ(to_string(SolverMethod::adams), "adams");
  EXPECT_STREQ(to_string(SolverMethod::rk45), "rk45");
  EXPECT_STREQ(to_string(SolverMethod::radau), "radau");
}

TEST(DenseLuSolver, GivesExactlyTheResultsOfSundialsDense) {
  // make_dense_lu_solver (the linear solver of bdf) claims SUNLinSol_Dense's algorithm, pivots and
  // operation order: on the same matrices (random, so that rows get swapped, and sizes 1 to 30,
  // 24 = the n = 10 snake) both give bit-identical solutions (exact equality), and both report a
  // singular matrix as a recoverable setup failure (> 0).
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n : {1, 2, 3, 7, 24, 30}) {
    N_Vector b = N_VNew_Serial(n, ctx), x_ref = N_VNew_Serial(n, ctx), x = N_VNew_Serial(n, ctx);
    SUNMatrix A_ref = SUNDenseMatrix(n, n, ctx), A = SUNDenseMatrix(n, n, ctx);
    SUNLinearSolver ls_ref = SUNLinSol_Dense(b, A_ref, ctx), ls = make_dense_lu_solver(ctx, n);
    ASSERT_EQ(SUNLinSolInitialize(ls_ref), 0);
    ASSERT_EQ(SUNLinSolInitialize(ls), 0);
    for (int trial = 0; trial < 3; ++trial) {
      for (int k = 0; k < n * n; ++k) SUNDenseMatrix_Data(A_ref)[k] = SUNDenseMatrix_Data(A)[k] = U(rng);
      for (int i = 0; i < n; ++i) N_VGetArrayPointer(b)[i] = U(rng);
      ASSERT_EQ(SUNLinSolSetup(ls_ref, A_ref), 0);
      ASSERT_EQ(SUNLinSolSetup(ls, A), 0);
      for (int k = 0; k < n * n; ++k) EXPECT_EQ(SUNDenseMatrix_Data(A)[k], SUNDenseMatrix_Data(A_ref)[k]);
      ASSERT_EQ(SUNLinSolSolve(ls_ref, A_ref, x_ref, b, 0.0), 0);
      ASSERT_EQ(SUNLinSolSolve(ls, A, x, b, 0.0), 0);
      for (int i = 0; i < n; ++i) EXPECT_EQ(N_VGetArrayPointer(x)[i], N_VGetArrayPointer(x_ref)[i]) << "n = " << n;
      // in place (x = b), as CVODES calls it
      ASSERT_EQ(SUNLinSolSolve(ls, A, b, b, 0.0), 0);
      for (int i = 0; i < n; ++i) EXPECT_EQ(N_VGetArrayPointer(b)[i], N_VGetArrayPointer(x_ref)[i]);
    }
    // singular: a zero column
    for (int k = 0; k < n * n; ++k) SUNDenseMatrix_Data(A_ref)[k] = SUNDenseMatrix_Data(A)[k] = U(rng);
    for (int i = 0; i < n; ++i)
      SUNDenseMatrix_Data(A_ref)[(n - 1) * n + i] = SUNDenseMatrix_Data(A)[(n - 1) * n + i] = 0.0;
    EXPECT_GT(SUNLinSolSetup(ls_ref, A_ref), 0);
    EXPECT_GT(SUNLinSolSetup(ls, A), 0);
    SUNLinSolFree(ls);
    SUNLinSolFree(ls_ref);
    SUNMatDestroy(A);
    SUNMatDestroy(A_ref);
    for (N_Vector v : {b, x_ref, x}) N_VDestroy(v);
  }
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace eelab
