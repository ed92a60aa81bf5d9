// Tests of sim/snake_system: the snake robot driven through its joint PD controller, its energy
// quadratures and audit, and the paper-level results of complete runs (reference cases of
// /work/shared/reference-cases.csv, solver agreement, COT convention and trends).

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "models/snake_newton_euler.hpp"
#include "sim/simulate.hpp"
#include "sim/snake_system.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::kDeg;
using test::sci;

SnakeSpec snake_spec(int n, GaitPattern pattern = GaitPattern::lateral, double alpha = 30, double omega = 120,
                     double delta = 40, double gamma = 0) {
  SnakeSpec s;
  s.params.links = n;
  s.gait.pattern = pattern;
  s.gait.alpha_deg = alpha;
  s.gait.omega_deg_s = omega;
  s.gait.delta_deg = delta;
  s.gait.gamma_deg = gamma;
  return s;
}

// A random state near the gait's range: θ ∈ [−1, 1], θ̇ ∈ [−2, 2], ṗ ∈ [−0.5, 0.5].
std::vector<double> random_state(int n, std::mt19937& rng) {
  const Eigen::VectorXd x = test::random_snake_state(n, rng, {.angle = 1, .position = 3, .rate = 2, .velocity = 0.5});
  return {x.data(), x.data() + x.size()};
}

TEST(SnakeSystem, SizesAndConstants) {
  // state 2n+4, quadratures kBreakdown + (n−1) joint energies, mass n m (links only, the COT's
  // mass), gait period 2π/ω (ω = 120°/s → 3 s).
  const SnakeSystem sys(snake_spec(7));
  EXPECT_EQ(sys.state_size(), 18);
  EXPECT_EQ(sys.quadrature_size(), kBreakdown + 6);
  EXPECT_EQ(sys.breakdown_size(), 6);
  EXPECT_DOUBLE_EQ(sys.mass_kg(), 7 * 0.6597);
  EXPECT_NEAR(sys.cycle_period_s(), 3.0, 1e-12);
}

TEST(SnakeSystem, InitialStateFollowsTheGait) {
  // model-notes §1: φ(0) = φ*(0), φ̇(0) = φ̇*(0), θ̄(0) = 0, θ̄̇(0) = 0, p(0) = ṗ(0) = 0, with φ* from
  // the paper's eq. 19 evaluated here (φ_i = θ_i − θ_{i+1}). Tolerance 1e-12.
  for (auto pattern : {GaitPattern::lateral, GaitPattern::eel}) {
    const int n = 6;
    const SnakeSpec spec = snake_spec(n, pattern, 35, 90, 50, -3);
    const SnakeSystem sys(spec);
    std::vector<double> x(sys.state_size());
    sys.initial_state(x.data());
    double mean = 0, mean_rate = 0;
    for (int i = 0; i < n; ++i) {
      mean += x[i] / n;
      mean_rate += x[n + 2 + i] / n;
    }
    EXPECT_NEAR(mean, 0.0, 1e-12);
    EXPECT_NEAR(mean_rate, 0.0, 1e-12);
    for (int i = 1; i <= n - 1; ++i) {
      const double g = pattern == GaitPattern::lateral ? 1.0 : double(n - i) / (n + 1);
      const double a = 35 * kDeg * g, ph = (i - 1) * 50 * kDeg;
      EXPECT_NEAR(x[i - 1] - x[i], a * std::sin(ph) - 3 * kDeg, 1e-12);
      EXPECT_NEAR(x[n + 2 + i - 1] - x[n + 2 + i], a * 90 * kDeg * std::cos(ph), 1e-12);
    }
    for (int k : {n, n + 1, 2 * n + 2, 2 * n + 3}) EXPECT_EQ(x[k], 0.0);
  }
}

TEST(SnakeSystem, ControlIsThePdLawOfEq20) {
  // u_i = φ̈*_i + kp (φ*_i − φ_i) + kd (φ̇*_i − φ̇_i) (paper eq. 20), with φ* from eq. 19 evaluated
  // here and φ = Dθ from the state, for non-default gains. Tolerance 1e-11 N m.
  const int n = 5;
  SnakeSpec spec = snake_spec(n, GaitPattern::eel, 30, 120, 40, 2);
  spec.kp = 150;
  spec.kd = 7;
  SnakeSystem sys(spec);
  std::mt19937 rng(3);
  const std::vector<double> x = random_state(n, rng);
  const double t = 1.7, w = 120 * kDeg;
  const Eigen::VectorXd u = sys.control(t, x.data());
  ASSERT_EQ(u.size(), n - 1);
  for (int i = 1; i <= n - 1; ++i) {
    const double a = 30 * kDeg * double(n - i) / (n + 1), arg = w * t + (i - 1) * 40 * kDeg;
    const double ref = a * std::sin(arg) + 2 * kDeg, refd = a * w * std::cos(arg), refdd = -a * w * w * std::sin(arg);
    const double phi = x[i - 1] - x[i], phid = x[n + 2 + i - 1] - x[n + 2 + i];
    EXPECT_NEAR(u[i - 1], refdd + 150 * (ref - phi) + 7 * (refd - phid), 1e-11);
  }
}

TEST(SnakeSystem, RhsIsTheNewtonEulerDynamicsUnderTheController) {
  // ẋ = [θ̇; ṗ; a] with a from the Newton-Euler formulation (independent of the closed form used by
  // the system) for u = control(t, x). Tolerance 1e-10 relative to the accelerations' scale
  // (acceptance criterion of the two formulations).
  for (const auto& cur : {std::array<double, 2>{0, 0}, std::array<double, 2>{0.2, 0.1}}) {
    const int n = 8;
    SnakeSpec spec = snake_spec(n);
    spec.params.current_m_s = cur;
    SnakeSystem sys(spec);
    std::mt19937 rng(5);
    for (int trial = 0; trial < 5; ++trial) {
      const std::vector<double> x = random_state(n, rng);
      std::vector<double> xdot(sys.state_size());
      const double t = 0.3 * trial;
      ASSERT_TRUE(sys.rhs(t, x.data(), xdot.data()));
      const Eigen::VectorXd u = sys.control(t, x.data());
      const Eigen::VectorXd xs = Eigen::Map<const Eigen::VectorXd>(x.data(), 2 * n + 4);
      const Eigen::VectorXd a = newton_euler_accelerations(spec.params, xs, u);
      for (int k = 0; k < n + 2; ++k) EXPECT_EQ(xdot[k], x[n + 2 + k]);
      const double scale = std::max(1.0, a.cwiseAbs().maxCoeff());
      for (int k = 0; k < n + 2; ++k) EXPECT_NEAR(xdot[n + 2 + k], a[k], 1e-10 * scale);
    }
  }
}

TEST(SnakeSystem, QuadraturesAreTheEnergyIntegrands) {
  // P = Σ u_i φ̇_i (eq. 24 integrand) split per joint, |P|, max(P, 0), the fluid power of the model
  // at the accelerations of (t, x) and the CM speed |ṗ|. power() is P. Tolerance 1e-12 (rounding).
  const int n = 6;
  SnakeSystem sys(snake_spec(n, GaitPattern::lateral));
  SnakeSystem ref(snake_spec(n, GaitPattern::lateral));
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<double> x = random_state(n, rng);
    const double t = 0.41 * trial;
    std::vector<double> q(sys.quadrature_size()), xdot(sys.state_size());
    ASSERT_TRUE(sys.rhs(t, x.data(), xdot.data()));
    ASSERT_TRUE(sys.quadrature_rhs(t, x.data(), q.data()));
    const Eigen::VectorXd u = ref.control(t, x.data());
    double p = 0;
    for (int i = 0; i < n - 1; ++i) {
      const double pi = u[i] * (x[n + 2 + i] - x[n + 3 + i]);
      EXPECT_NEAR(q[kBreakdown + i], pi, 1e-12);
      p += pi;
    }
    EXPECT_NEAR(q[kEnergy], p, 1e-12);
    EXPECT_NEAR(q[kEnergyAbs], std::abs(p), 1e-12);
    EXPECT_NEAR(q[kEnergyPos], std::max(p, 0.0), 1e-12);
    EXPECT_NEAR(q[kPath], std::hypot(x[2 * n + 2], x[2 * n + 3]), 1e-15);
    SnakeWorkspace ws(n);
    const Eigen::Map<const Eigen::VectorXd> xs(x.data(), 2 * n + 4);
    const Eigen::VectorXd acc = Eigen::Map<const Eigen::VectorXd>(xdot.data() + n + 2, n + 2);
    EXPECT_NEAR(q[kFluid], ref.model().fluid_power(xs, acc, ws), 1e-12);
    EXPECT_NEAR(sys.power(t, x.data()), p, 1e-12);
  }
}

TEST(SnakeSystem, QuadratureAtAStateNoRhsHasSeenHasTheFluidPowerOfThatState) {
  // The cache-miss path (what CVODES takes nearly always): quadrature_rhs(t, x) with no rhs at
  // (t, x) computes the accelerations and the fluid power in one call; kFluid must equal
  // fluid_power(x, accelerations(x, control(t, x))) of the model. Tolerance 1e-12 (rounding).
  for (const auto& cur : {std::array<double, 2>{0, 0}, std::array<double, 2>{0.2, 0.1}}) {
    const int n = 7;
    SnakeSpec spec = snake_spec(n);
    spec.params.current_m_s = cur;
    SnakeSystem sys(spec), ref(spec);
    std::mt19937 rng(19);
    std::vector<double> xdot(sys.state_size()), q(sys.quadrature_size());
    for (int trial = 0; trial < 4; ++trial) {
      const std::vector<double> x = random_state(n, rng), x_other = random_state(n, rng);
      const double t = 0.37 * trial;
      ASSERT_TRUE(sys.rhs(t, x_other.data(), xdot.data()));  // the cache holds another state
      ASSERT_TRUE(sys.quadrature_rhs(t, x.data(), q.data()));
      const Eigen::VectorXd u = ref.control(t, x.data());
      const Eigen::Map<const Eigen::VectorXd> xs(x.data(), 2 * n + 4);
      SnakeWorkspace ws(n);
      Eigen::VectorXd acc(n + 2);
      ref.model().accelerations(xs, u, ws, acc);
      const double p = ref.model().fluid_power(xs, acc, ws);
      EXPECT_NEAR(q[kFluid], p, 1e-12 * std::max(1.0, std::abs(p)));
    }
  }
}

TEST(SnakeSystem, QuadraturesDoNotDependOnTheCallHistory) {
  // quadrature_rhs(t, x) reuses the accelerations of the last rhs() call when (t, x) match. The
  // result must be the same whatever was evaluated before: compare against a fresh system after
  // the sequence rhs(t1, x1), quadrature(t2, x2), quadrature(t1, x1). (Before the fix in
  // snake_system.cpp the last call reused the accelerations of (t2, x2).) Exact equality.
  const int n = 5;
  SnakeSystem sys(snake_spec(n));
  std::mt19937 rng(13);
  const std::vector<double> x1 = random_state(n, rng), x2 = random_state(n, rng);
  const double t1 = 0.2, t2 = 0.9;
  std::vector<double> xdot(sys.state_size()), q(sys.quadrature_size()), qref(sys.quadrature_size());
  sys.rhs(t1, x1.data(), xdot.data());
  sys.quadrature_rhs(t2, x2.data(), q.data());
  sys.quadrature_rhs(t1, x1.data(), q.data());
  SnakeSystem fresh(snake_spec(n));
  fresh.quadrature_rhs(t1, x1.data(), qref.data());
  for (int k = 0; k < sys.quadrature_size(); ++k) EXPECT_EQ(q[k], qref[k]) << "quadrature " << k;
}

TEST(SnakeSystem, OutputsOfTheState) {
  // position = (px, py, 0), attitude = (0, 0, θ̄), speed = |ṗ|, forward speed = v̄_t (model-notes §1).
  const int n = 4;
  SnakeSystem sys(snake_spec(n));
  std::mt19937 rng(17);
  const std::vector<double> x = random_state(n, rng);
  const double heading = (x[0] + x[1] + x[2] + x[3]) / 4;
  EXPECT_EQ(sys.position(x.data()), Eigen::Vector3d(x[n], x[n + 1], 0.0));
  EXPECT_NEAR(sys.attitude(x.data()).z(), heading, 1e-15);
  EXPECT_EQ(sys.attitude(x.data()).head<2>(), Eigen::Vector2d::Zero());
  EXPECT_NEAR(sys.speed(x.data()), std::hypot(x[2 * n + 2], x[2 * n + 3]), 1e-15);
  EXPECT_NEAR(sys.forward_speed(x.data()), x[2 * n + 2] * std::cos(heading) + x[2 * n + 3] * std::sin(heading), 1e-15);
}

// ---- complete runs --------------------------------------------------------------------------

RunSpec snake_run(const SnakeSpec& snake, SolverMethod method, double tol, double rate_hz = 0.0) {
  RunSpec r;
  r.robot = RobotKind::snake;
  r.snake = snake;
  r.solver.method = method;
  r.solver.rtol = r.solver.atol = tol;
  r.output.rate_hz = rate_hz;
  return r;
}

double cot_denominator(int n) { return n * 0.6597 * kGravity * 4.0; }  // n m g d with d = 4 m

TEST(SnakeRun, EnergyBalanceResidualAtTightTolerance) {
  // The audit closes the balance  work = ΔKE_rigid + ∫ P_fluid dt  (rigid-body power balance,
  // checked pointwise in tests/models). With rtol = atol = 1e-10 the quadratures are accurate to
  // ~1e-9 relative, so the residual must be below 1e-6 (acceptance criterion; observed ~1e-9).
  for (int n : {5, 10}) {
    const RunResult r = simulate(snake_run(snake_spec(n), SolverMethod::bdf, 1e-10));
    ASSERT_EQ(r.status, RunStatus::completed) << r.message;
    EXPECT_LT(r.audit.residual, 1e-6) << "n = " << n;
    RecordProperty(n == 5 ? "residual_n5" : "residual_n10", sci(r.audit.residual));
    // the components add up as documented in run_result.hpp (definition, rounding only)
    const EnergyAudit& a = r.audit;
    EXPECT_NEAR(a.actuator_work_j, r.energy_j, 1e-15 * std::abs(r.energy_j));
    EXPECT_EQ(a.potential_change_j, 0.0);  // planar snake: no potential
    const double scale = std::max({r.energy_abs_j, std::abs(a.kinetic_rigid_change_j) +
                                                       std::abs(a.kinetic_added_change_j) + std::abs(a.dissipated_j)});
    EXPECT_NEAR(
        a.residual,
        std::abs(a.actuator_work_j - (a.kinetic_rigid_change_j + a.kinetic_added_change_j + a.dissipated_j)) / scale,
        1e-12);
  }
}

struct AgreementCase {
  int n;
  GaitPattern pattern;
};

class SolverAgreement : public ::testing::TestWithParam<AgreementCase> {};

TEST_P(SolverAgreement, BdfAndRk45AgreeOnEnergyAndTime) {
  // Two unrelated integrators (CVODES BDF with a Newton iteration, Dormand-Prince 5(4)) at
  // rtol = atol = 1e-10 at the default gait (α = 30°, ω = 120°/s, δ = 40°): Es and the time to 4 m
  // must agree to 1e-7 relative (acceptance criterion; each is accurate to ~1e-9). Also per run:
  // Es / COT = n m g · 4 m (COT = E / (n m g d), paper Table 2 convention) to rounding.
  const AgreementCase c = GetParam();
  const SnakeSpec spec = snake_spec(c.n, c.pattern);
  const RunResult b = simulate(snake_run(spec, SolverMethod::bdf, 1e-10));
  const RunResult k = simulate(snake_run(spec, SolverMethod::rk45, 1e-10));
  ASSERT_EQ(b.status, RunStatus::completed) << b.message;
  ASSERT_EQ(k.status, RunStatus::completed) << k.message;
  const double dE = std::abs(b.energy_j / k.energy_j - 1), dT = std::abs(b.time_s / k.time_s - 1);
  EXPECT_LT(dE, 1e-7) << "bdf " << b.energy_j << " J, rk45 " << k.energy_j << " J";
  EXPECT_LT(dT, 1e-7) << "bdf " << b.time_s << " s, rk45 " << k.time_s << " s";
  RecordProperty("rel_diff_energy", sci(dE));
  RecordProperty("rel_diff_time", sci(dT));
  for (const RunResult* r : {&b, &k}) {
    ASSERT_TRUE(r->cot.has_value());
    EXPECT_NEAR(r->energy_j / *r->cot, cot_denominator(c.n), 1e-12 * cot_denominator(c.n));
    EXPECT_LT(r->audit.residual, 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultGait, SolverAgreement,
                         ::testing::Values(AgreementCase{5, GaitPattern::lateral}, AgreementCase{5, GaitPattern::eel},
                                           AgreementCase{10, GaitPattern::lateral}, AgreementCase{10, GaitPattern::eel},
                                           AgreementCase{20, GaitPattern::lateral},
                                           AgreementCase{20, GaitPattern::eel}),
                         [](const ::testing::TestParamInfo<AgreementCase>& i) {
                           std::string name = std::to_string(i.param.n);
                           name.insert(0, 1, 'n');
                           name += i.param.pattern == GaitPattern::lateral ? "_lateral" : "_eel";
                           return name;
                         });

struct ReferenceCase {
  int n;
  GaitPattern pattern;
  double alpha, omega, delta, gamma;
  double time_s, energy_j, cot, px, py;
};

class ReferenceCases : public ::testing::TestWithParam<ReferenceCase> {};

TEST_P(ReferenceCases, MatchTheIndependentImplementation) {
  // /work/shared/reference-cases.csv: an independent implementation (Radau at rtol 1e-9, checked
  // against LSODA at 1e-10: self-consistency check_rel ≤ 2.3e-9), printed to 9 significant digits.
  // Here: CVODES BDF at rtol = atol = 1e-10 (observed difference ≤ 6e-9). Tolerance 5e-8
  // relative for time, energy and COT and 5e-8 m for the final CM (≈ 10× the observed error,
  // while a wrong sign or head/tail convention changes these at the 1e-2 level and more).
  const ReferenceCase c = GetParam();
  const RunResult r =
      simulate(snake_run(snake_spec(c.n, c.pattern, c.alpha, c.omega, c.delta, c.gamma), SolverMethod::bdf, 1e-10));
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  ASSERT_TRUE(r.cot.has_value());
  EXPECT_NEAR(r.time_s, c.time_s, 5e-8 * c.time_s);
  EXPECT_NEAR(r.energy_j, c.energy_j, 5e-8 * c.energy_j);
  EXPECT_NEAR(*r.cot, c.cot, 5e-8 * c.cot);
  EXPECT_NEAR(r.final_sample.x_m, c.px, 5e-8);
  EXPECT_NEAR(r.final_sample.y_m, c.py, 5e-8);
  EXPECT_NEAR(r.energy_j / *r.cot, cot_denominator(c.n), 1e-12 * cot_denominator(c.n));
  RecordProperty("rel_diff_energy", sci(r.energy_j / c.energy_j - 1));
}

INSTANTIATE_TEST_SUITE_P(Csv, ReferenceCases,
                         ::testing::Values(ReferenceCase{5, GaitPattern::eel, 40, 90, 50, 0, 32.9476061, 3.83594837,
                                                         0.0296365241, 3.99993815, 0.0222440287},
                                           ReferenceCase{10, GaitPattern::lateral, 40, 90, 50, 0, 12.2966431,
                                                         9.72269429, 0.0375587515, 3.95006247, -0.630084489},
                                           ReferenceCase{15, GaitPattern::eel, 30, 150, 30, -3, 5.83862266, 77.88839,
                                                         0.200588479, 3.85031935, 1.08399304}),
                         [](const ::testing::TestParamInfo<ReferenceCase>& i) {
                           std::string name = std::to_string(i.param.n);
                           name.insert(0, 1, 'n');
                           return name;
                         });

TEST(SnakeRun, EnergyGrowsWithTheNumberOfLinks) {
  // Paper (sect. 6): energy and COT grow with n. At the default gait (α = 30°, ω = 120°/s,
  // δ = 40°) Es grows strictly with n = 5, 10, 20 for both gaits, and COT(5) < COT(10), COT(20).
  // NOTE: at this fixed δ the COT is NOT monotonic: COT(20) < COT(10) (lateral 0.0789 vs 0.0805,
  // eel 0.0658 vs 0.0722; checked with bdf and rk45 at 1e-10) — see the next test for the reading
  // under which the paper's claim holds. rtol 1e-8: differences are ≥ 2 % against errors ~1e-7.
  for (auto pattern : {GaitPattern::lateral, GaitPattern::eel}) {
    double e[3], cot[3];
    int k = 0;
    for (int n : {5, 10, 20}) {
      const RunResult r = simulate(snake_run(snake_spec(n, pattern), SolverMethod::bdf, 1e-8));
      ASSERT_EQ(r.status, RunStatus::completed);
      e[k] = r.energy_j;
      cot[k] = *r.cot;
      EXPECT_NEAR(r.energy_j / *r.cot, cot_denominator(n), 1e-12 * cot_denominator(n));
      ++k;
    }
    EXPECT_LT(e[0], e[1]);
    EXPECT_LT(e[1], e[2]);
    EXPECT_LT(cot[0], cot[1]);
    EXPECT_LT(cot[0], cot[2]);
  }
}

TEST(SnakeRun, CotGrowsWithTheNumberOfLinksForOneBodyWave) {
  // model-notes §1: the paper's sub-figures (a) are reproduced only with δ = 360°/(n−1), one body
  // wave for every n. Under that reading (α = 30°, ω = 120°/s) COT grows strictly with n = 5, 10, 20
  // for both gaits, as the paper claims (observed 0.016 < 0.080 < 0.58 lateral, 0.016 < 0.072 < 0.34 eel).
  for (auto pattern : {GaitPattern::lateral, GaitPattern::eel}) {
    double cot[3];
    int k = 0;
    for (int n : {5, 10, 20}) {
      const RunResult r =
          simulate(snake_run(snake_spec(n, pattern, 30, 120, 360.0 / (n - 1)), SolverMethod::bdf, 1e-8));
      ASSERT_EQ(r.status, RunStatus::completed);
      cot[k++] = *r.cot;
    }
    EXPECT_LT(cot[0], cot[1]);
    EXPECT_LT(cot[1], cot[2]);
  }
}

}  // namespace
}  // namespace eelab
