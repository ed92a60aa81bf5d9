// Tests of sim/radau_integrator: its constants against the published Radau IIA (order 5) values,
// and the integrator on problems with analytic solutions: a stiff linear system, a stiff
// second-order system solved with and without its declared structure, a quadrature that only the
// error test keeps accurate, and the snake run of issue 14 against a 1e-10 bdf run.
// (The method's behaviour at stop times, step limits and failing right-hand sides is tested with
// the other methods in integrator_test.cpp, simulate_test.cpp and dense_maxima_test.cpp.)

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <complex>
#include <string>

#include "sim/radau_integrator.hpp"
#include "sim/simulate.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::sci;

TEST(RadauTableau, MatchesThePublishedCoefficients) {
  // Hairer & Wanner, Solving ODEs II, Table IV.5.6 (Radau IIA, order 5), in closed form.
  const RadauTableau& r = radau_tableau();
  const double s6 = std::sqrt(6.0);
  const double A[3][3] = {{(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225},
                          {(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225},
                          {(16 - s6) / 36, (16 + s6) / 36, 1.0 / 9}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.A(i, j), A[i][j], 1e-15) << i << "," << j;
    EXPECT_NEAR(r.b(i), A[2][i], 1e-15);
  }
  EXPECT_NEAR(r.c(0), (4 - s6) / 10, 1e-16);
  EXPECT_NEAR(r.c(1), (4 + s6) / 10, 1e-16);
  EXPECT_EQ(r.c(2), 1.0);
  // The eigenvalues of A⁻¹ (the roots of the collocation polynomial's Padé denominator):
  // γ = 3 + 3^(2/3) − 3^(1/3), α ± iβ = 3 + (3^(1/3) − 3^(2/3))/2 ± i (3^(5/6) + 3^(7/6))/2.
  EXPECT_NEAR(r.gamma, 3 + std::cbrt(9.0) - std::cbrt(3.0), 1e-13);
  EXPECT_NEAR(r.alpha, 3 + 0.5 * (std::cbrt(3.0) - std::cbrt(9.0)), 1e-13);
  EXPECT_NEAR(r.beta, 0.5 * (std::pow(3.0, 5.0 / 6) + std::pow(3.0, 7.0 / 6)), 1e-13);
  // T⁻¹ A⁻¹ T = [γ 0 0; 0 α β; 0 −β α], the form radau's Newton iteration relies on.
  Eigen::Matrix3d L;
  L << r.gamma, 0, 0, 0, r.alpha, r.beta, 0, -r.beta, r.alpha;
  EXPECT_LT((r.TI * r.A.inverse() * r.T - L).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.TI * r.T - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-13);
  // The embedded formula is of order 3: Σ b̂ c^(k−1) + [k = 1]/γ = 1/k, k = 1..3, and the error
  // weights are RADAU5's (and SciPy's Radau): E = (−13 − 7√6, −13 + 7√6, −1)/3.
  for (int k = 1; k <= 3; ++k) {
    double s = (k == 1) ? 1.0 / r.gamma : 0.0;
    for (int i = 0; i < 3; ++i) s += r.bhat(i) * std::pow(r.c(i), k - 1);
    EXPECT_NEAR(s, 1.0 / k, 1e-14) << "k = " << k;
  }
  EXPECT_NEAR(r.E(0), (-13 - 7 * s6) / 3, 1e-12);
  EXPECT_NEAR(r.E(1), (-13 + 7 * s6) / 3, 1e-12);
  EXPECT_NEAR(r.E(2), -1.0 / 3, 1e-12);
  // Dense output: y_n + Σ_k Q_k s^(k+1), Q = P Z, passes through the stages at s = c_i.
  const Eigen::Vector3d Z(0.3, -1.1, 2.5);
  const Eigen::Vector3d Q = r.P * Z;
  for (int i = 0; i < 3; ++i) {
    const double s = r.c(i);
    EXPECT_NEAR(Q(0) * s + Q(1) * s * s + Q(2) * s * s * s, Z(i), 1e-14);
  }
}

SolverSettings radau(double tol) {
  SolverSettings s;
  s.method = SolverMethod::radau;
  s.rtol = s.atol = tol;
  return s;
}

// y' = M y with eigenvalues −1 and −10⁴ (M = V diag(−1, −10⁴) V⁻¹, V = [1 1; 1 −1]), y(0) = (2, 0):
// y = (e^{−t} + e^{−10⁴t}, e^{−t} − e^{−10⁴t}); quadrature q' = y₁: q = 1 − e^{−t} + (1 − e^{−10⁴t})/10⁴.
class StiffLinear final : public OdeSystem {
 public:
  static constexpr double kFast = 1e4;
  int state_size() const override { return 2; }
  int quadrature_size() const override { return 1; }
  bool rhs(double, const double* x, double* xdot) override {
    const double a = -0.5 * (1 + kFast), b = -0.5 * (1 - kFast);  // M = [a b; b a]
    xdot[0] = a * x[0] + b * x[1];
    xdot[1] = b * x[0] + a * x[1];
    return true;
  }
  bool quadrature_rhs(double, const double* x, double* qdot) override {
    qdot[0] = x[0];
    return true;
  }
};

TEST(Radau, StiffLinearSystemFollowsTheExactSolutionInFewSteps) {
  StiffLinear sys;
  auto integ = make_radau_integrator(sys, radau(1e-8));
  const double x0[2] = {2.0, 0.0}, q0[1] = {0.0};
  integ->reset(0.0, x0, q0);
  double worst[2] = {0.0, 0.0};  // at the step ends, inside the steps
  while (integ->t() < 10.0) {
    ASSERT_TRUE(integ->step(10.0)) << integ->error();
    for (int inside = 0; inside < 2; ++inside) {
      const double t = integ->t_prev() + (inside ? 0.3 : 1.0) * (integ->t() - integ->t_prev());
      double x[2], q[1];
      integ->interpolate(t, x, q);
      const double es = std::exp(-t), ef = std::exp(-StiffLinear::kFast * t);
      worst[inside] = std::max({worst[inside], std::abs(x[0] - (es + ef)), std::abs(x[1] - (es - ef)),
                                std::abs(q[0] - (1 - es + (1 - ef) / StiffLinear::kFast))});
    }
  }
  EXPECT_EQ(integ->t(), 10.0);
  RecordProperty("worst_at_step_ends", sci(worst[0]));
  RecordProperty("worst_inside_steps", sci(worst[1]));
  // The global error at the step ends stays at the tolerance; inside a step the dense output is
  // the cubic collocation polynomial (order 3), measured up to 5.3e-8 here. Bound: 1e-7, which
  // CVODES's bdf at the same tolerance reaches on this problem at its step ends already (1.1e-7).
  EXPECT_LT(worst[0], 1e-8);
  EXPECT_LT(worst[1], 1e-7);
  // An explicit method needs |h λ| ≲ 3.3 (h ≲ 0.33 ms, ≥ 30 000 steps over 10 s); L-stable radau
  // follows the slow mode.
  EXPECT_LT(integ->stats().steps, 200);
}

TEST(Radau, ARemainderOfAFewUlpsBeforeTheStopTimeIsStepped) {
  // A step must never fail for lack of room: t_stop a few ulps beyond t (asked for explicitly, or
  // left by a step that ended just short of it) is reached by one more step ending on it.
  StiffLinear sys;
  auto integ = make_radau_integrator(sys, radau(1e-8));
  const double x0[2] = {2.0, 0.0}, q0[1] = {0.0};
  integ->reset(0.0, x0, q0);
  while (integ->t() < 1.0) ASSERT_TRUE(integ->step(1.0)) << integ->error();
  const double t_stop = std::nextafter(std::nextafter(1.0, 2.0), 2.0);
  ASSERT_TRUE(integ->step(t_stop)) << integ->error();
  EXPECT_EQ(integ->t(), t_stop);
  double x[2], q[1];
  integ->interpolate(t_stop, x, q);
  EXPECT_NEAR(x[0], std::exp(-1.0), 1e-8);
  // Steps that would end within 1e-4 h of t_stop are stretched to it: every step ends on the
  // stop time or at least 1e-4 of a step before it.
  integ->reset(0.0, x0, q0);
  const double t_end = 2.345;
  while (integ->t() < t_end) {
    ASSERT_TRUE(integ->step(t_end)) << integ->error();
    const double h = integ->t() - integ->t_prev();
    EXPECT_TRUE(integ->t() == t_end || t_end - integ->t() > 1e-4 * h);
  }
}

// Two masses, x'' = −K x − C x' (K, C symmetric positive definite, C stiff), as a first-order
// system [x; v]. `structured` declares the second-order structure (OdeSystem::second_order_size),
// so radau eliminates the position block; the solution must not change beyond the tolerance.
class TwoMasses final : public OdeSystem {
 public:
  explicit TwoMasses(bool structured) : structured_(structured) {
    K << 40, -10, -10, 25;
    C << 3000, -1000, -1000, 2000;
  }
  int state_size() const override { return 4; }
  int quadrature_size() const override { return 1; }
  int second_order_size() const override { return structured_ ? 2 : 0; }
  bool rhs(double, const double* x, double* xdot) override {
    const Eigen::Vector2d p(x[0], x[1]), v(x[2], x[3]);
    const Eigen::Vector2d a = -K * p - C * v;
    xdot[0] = v(0), xdot[1] = v(1), xdot[2] = a(0), xdot[3] = a(1);
    return true;
  }
  bool quadrature_rhs(double, const double* x, double* qdot) override {  // power of the damper
    const Eigen::Vector2d v(x[2], x[3]);
    qdot[0] = v.dot(C * v);
    return true;
  }
  // x(t) = exp(S t) x0 with S = [0 I; −K −C], by the eigen-decomposition of S.
  Eigen::Vector4d exact(double t, const Eigen::Vector4d& x0) const {
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
    S.topRightCorner<2, 2>().setIdentity();
    S.bottomLeftCorner<2, 2>() = -K;
    S.bottomRightCorner<2, 2>() = -C;
    Eigen::EigenSolver<Eigen::Matrix4d> es(S);
    const Eigen::Matrix4cd V = es.eigenvectors();
    Eigen::Vector4cd e = (es.eigenvalues() * t).array().exp();
    return (V * e.asDiagonal() * V.inverse() * x0.cast<std::complex<double>>()).real();
  }
  Eigen::Matrix2d K, C;

 private:
  bool structured_;
};

TEST(Radau, SecondOrderStructureKeepsTheSolution) {
  const Eigen::Vector4d x0(1.0, -0.5, 0.0, 0.0);
  double energy[2] = {0, 0};
  SolverStats stats[2];
  for (int structured = 0; structured < 2; ++structured) {
    TwoMasses sys(structured == 1);
    auto integ = make_radau_integrator(sys, radau(1e-9));
    const double q0[1] = {0.0};
    integ->reset(0.0, x0.data(), q0);
    double worst = 0.0;
    for (double t_out : {0.5, 1.0, 3.0, 20.0}) {
      while (integ->t() < t_out) ASSERT_TRUE(integ->step(20.0)) << integ->error();
      Eigen::Vector4d x;
      double q[1];
      integ->interpolate(t_out, x.data(), q);
      worst = std::max(worst, (x - sys.exact(t_out, x0)).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-8) << "structured " << structured;
    // Energy balance (unit masses): d/dt (½ xᵀKx + ½ vᵀv) = −vᵀCv, so the dissipated energy q(20)
    // is the initial ½ x0ᵀKx0 less the exact energy left at 20 s (the slow mode, λ ≈ −K/C, is
    // still decaying then).
    Eigen::Vector4d x;
    double q[1];
    integ->interpolate(20.0, x.data(), q);
    const Eigen::Vector4d xe = sys.exact(20.0, x0);
    const Eigen::Vector2d p0 = x0.head<2>(), pe = xe.head<2>(), ve = xe.tail<2>();
    const double left = 0.5 * pe.dot(sys.K * pe) + 0.5 * ve.dot(ve);
    EXPECT_NEAR(q[0], 0.5 * p0.dot(sys.K * p0) - left, 1e-8) << "structured " << structured;
    energy[structured] = q[0];
    stats[structured] = integ->stats();
    EXPECT_LT(integ->stats().steps, 400);
  }
  EXPECT_NEAR(energy[0], energy[1], 1e-8);
  // The eliminated system is the same Newton matrix (up to rounding), so the iteration takes the
  // same course: a wrong elimination still converges (simplified Newton) but needs more iterations.
  RecordProperty("steps", std::to_string(stats[0].steps) + " / " + std::to_string(stats[1].steps));
  RecordProperty("rhs_evals", std::to_string(stats[0].rhs_evals) + " / " + std::to_string(stats[1].rhs_evals));
  EXPECT_EQ(stats[0].steps, stats[1].steps);
  // (Measured: 330 / 330; with x_q = (r_q − x_v)/μ in the elimination, 330 / 339.) At most one
  // Newton iteration (3 evaluations) apart:
  EXPECT_LE(std::abs(stats[1].rhs_evals - stats[0].rhs_evals), 3);
}

// x' = 0 with the quadrature q' = cos(40 t): the state alone would let the step grow tenfold at
// every step; only the quadratures' share of the error test keeps q(5) = sin(200)/40 accurate.
class OnlyTheQuadratureMoves final : public OdeSystem {
 public:
  int state_size() const override { return 1; }
  int quadrature_size() const override { return 1; }
  bool rhs(double, const double*, double* xdot) override {
    xdot[0] = 0.0;
    return true;
  }
  bool quadrature_rhs(double t, const double*, double* qdot) override {
    qdot[0] = std::cos(40.0 * t);
    return true;
  }
};

TEST(Radau, QuadraturesAreUnderErrorControl) {
  OnlyTheQuadratureMoves sys;
  auto integ = make_radau_integrator(sys, radau(1e-8));
  const double x0[1] = {1.0}, q0[1] = {0.0};
  integ->reset(0.0, x0, q0);
  while (integ->t() < 5.0) ASSERT_TRUE(integ->step(5.0)) << integ->error();
  double x[1], q[1];
  integ->interpolate(5.0, x, q);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_NEAR(q[0], std::sin(200.0) / 40.0, 1e-8);
  EXPECT_GT(integ->stats().steps, 50);  // 32 periods of cos(40 t) need steps well below a period
}

RunSpec snake_case(int links, SolverMethod method, double tol) {
  RunSpec spec;  // the defaults are the issue's case (sim/run_spec.hpp)
  spec.robot = RobotKind::snake;
  spec.snake.params.links = links;
  spec.stop.distance_m = 4.0;
  spec.solver.method = method;
  spec.solver.rtol = spec.solver.atol = tol;
  spec.output.rate_hz = 0;
  return spec;
}

class RadauSnake : public ::testing::TestWithParam<int> {};

TEST_P(RadauSnake, MeetsIssue14sAccuracyCriterion) {
  // Issue 14, goal 1: the energy of the 4 m run (lateral α 30°, ω 120°/s, δ 40°) at rtol = atol
  // = 1e-8 within 1e-7 (relative) of a 1e-10 run; the reference is CVODES's bdf at 1e-10, an
  // independent integrator. The time to 4 m likewise.
  const int n = GetParam();
  const RunResult ref = simulate(snake_case(n, SolverMethod::bdf, 1e-10));
  const RunResult r = simulate(snake_case(n, SolverMethod::radau, 1e-8));
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  RecordProperty("energy_rel_diff", sci(std::abs(r.energy_j - ref.energy_j) / ref.energy_j));
  EXPECT_LT(std::abs(r.energy_j - ref.energy_j) / ref.energy_j, 1e-7) << r.energy_j << " vs " << ref.energy_j;
  EXPECT_LT(std::abs(r.time_s - ref.time_s) / ref.time_s, 1e-7) << r.time_s << " vs " << ref.time_s;
}

INSTANTIATE_TEST_SUITE_P(Sim, RadauSnake, ::testing::Values(5, 10, 20));

}  // namespace
}  // namespace eelab
