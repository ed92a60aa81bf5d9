// Tests of sim/rov_system: the ROV under constant thrust, its quadratures and audit, the
// conservation laws of the simulated motion, and the paper's set-up (sect. 5.2, model-notes §2).

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sim/rov_system.hpp"
#include "sim/simulate.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::kDeg;
using test::sci;

TEST(RovSystem, InitialStateFromThePapersSetUp) {
  // RovSpec defaults (model-notes §2): η(0) = 0, ν(0) = [0, 0, −2, 0, 0, 0]; the state is
  // [p; q; ν] with the identity quaternion. Angles and rates are given in degrees (converted).
  const RovSystem sys{RovSpec{}};
  std::vector<double> x(13);
  sys.initial_state(x.data());
  const std::vector<double> expected = {0, 0, 0, 1, 0, 0, 0, 0, 0, -2, 0, 0, 0};
  for (int i = 0; i < 13; ++i) EXPECT_NEAR(x[i], expected[i], 1e-15) << i;

  RovSpec spec;
  spec.initial_pose << 1, 2, 3, 10, 20, 30;         // m, deg
  spec.initial_velocity << 0.1, 0.2, 0.3, 4, 5, 6;  // m/s, deg/s
  const RovSystem sys2{spec};
  sys2.initial_state(x.data());
  const Eigen::Vector4d q = quaternion_from_euler(10 * kDeg, 20 * kDeg, 30 * kDeg);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[3 + i], q[i], 1e-15);
  EXPECT_NEAR(x[10], 4 * kDeg, 1e-15);
  EXPECT_NEAR(x[12], 6 * kDeg, 1e-15);
  EXPECT_EQ(x[2], 3.0);
  EXPECT_NEAR((sys2.attitude(x.data()) - Eigen::Vector3d(10, 20, 30) * kDeg).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(RovSystem, RhsAndQuadraturesAreTheModelAndTheEnergyIntegrands) {
  // rhs = RovModel::derivative with the spec's τ; quadratures: P = τ·ν (eq. 26 integrand) split
  // per DOF, |P|, max(P, 0), the damping power νᵀDν and the speed |ν₁| (= |R ν₁|). Tolerance 1e-9.
  RovSpec spec;
  spec.tau << 3000, -200, 100, 50, -40, 30;
  RovSystem sys(spec);
  EXPECT_EQ(sys.state_size(), 13);
  EXPECT_EQ(sys.quadrature_size(), kBreakdown + 6);
  EXPECT_EQ(sys.breakdown_size(), 6);
  EXPECT_EQ(sys.mass_kg(), 3184.0);
  EXPECT_EQ(sys.cycle_period_s(), 0.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Vector6d eta, nu;
    for (int i = 0; i < 6; ++i) {
      eta[i] = U(rng);
      nu[i] = U(rng);
    }
    const Vector13d x = RovModel::state_from_pose(eta, nu);
    Vector13d xdot, expected;
    ASSERT_TRUE(sys.rhs(0.0, x.data(), xdot.data()));
    sys.model().derivative(x, spec.tau, expected);
    EXPECT_EQ(xdot, expected);
    std::vector<double> q(sys.quadrature_size());
    ASSERT_TRUE(sys.quadrature_rhs(0.0, x.data(), q.data()));
    const double p = spec.tau.dot(nu);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(q[kBreakdown + i], spec.tau[i] * nu[i], 1e-9);
    EXPECT_NEAR(q[kEnergy], p, 1e-9);
    EXPECT_NEAR(q[kEnergyAbs], std::abs(p), 1e-9);
    EXPECT_NEAR(q[kEnergyPos], std::max(p, 0.0), 1e-9);
    EXPECT_NEAR(q[kFluid], nu.dot(spec.params.D * nu), 1e-9);
    EXPECT_NEAR(q[kPath], nu.head<3>().norm(), 1e-15);
    EXPECT_NEAR(sys.power(0.0, x.data()), p, 1e-9);
    EXPECT_EQ(sys.position(x.data()), Eigen::Vector3d(eta.head<3>()));
    EXPECT_NEAR(sys.speed(x.data()), nu.head<3>().norm(), 1e-15);
    EXPECT_EQ(sys.forward_speed(x.data()), nu[0]);
  }
}

// A ROV run until t_end (distance unreachable) with the mechanical energy ½νᵀMν + U recomputed
// from the state at every output sample.
struct EnergyTrace {
  std::vector<double> t, e, ke;
  RunResult result;
};

EnergyTrace trace_energy(const RovSpec& spec, double t_end, double tol) {
  RovSystem sys(spec);
  StopSpec stop;
  stop.metric = DistanceMetric::rise;
  stop.distance_m = 1e6;
  stop.max_time_s = t_end;
  SolverSettings solver;
  solver.rtol = solver.atol = tol;
  OutputSpec out;
  out.rate_hz = 50;
  EnergyTrace tr;
  RunHooks hooks;
  hooks.keep_samples = false;
  hooks.on_sample = [&](const Sample& s, const double* x) {
    const Eigen::Map<const Vector13d> xs(x);
    tr.t.push_back(s.t_s);
    tr.ke.push_back(sys.model().kinetic_energy(xs.segment<6>(7)));
    tr.e.push_back(tr.ke.back() + sys.model().potential_energy(xs));
  };
  tr.result = simulate(sys, stop, solver, out, hooks);
  return tr;
}

class RovConservation : public ::testing::TestWithParam<CoriolisModel> {};

TEST_P(RovConservation, MechanicalEnergyIsConservedWithoutThrustAndDamping) {
  // τ = 0, D = 0: d/dt(½νᵀMν + U) = τ·ν − νᵀDν = 0 (conservation law; holds for either Coriolis
  // model because both C are skew-symmetric). The vehicle tumbles (statically unstable) through
  // ±90° pitch for 20 s. At rtol = atol = 1e-10 the observed drift is ≤ 7e-4 J on E = 7005 J and
  // swings of ≈ 1.4e4 J between kinetic and potential energy; tolerance 1e-6 · E(0) ≈ 7e-3 J.
  RovSpec spec;
  spec.tau.setZero();
  spec.params.D.setZero();
  spec.params.coriolis = GetParam();
  const EnergyTrace tr = trace_energy(spec, 20.0, 1e-10);
  ASSERT_EQ(tr.result.status, RunStatus::time_limit) << tr.result.message;
  ASSERT_GT(tr.e.size(), 1000u);
  EXPECT_NEAR(tr.e.front(), 0.5 * 3502.4 * 4.0, 1e-9);  // ½ m₁₁ w², U(0) = 0
  double worst = 0;
  for (double e : tr.e) worst = std::max(worst, std::abs(e - tr.e.front()));
  EXPECT_LT(worst, 1e-6 * tr.e.front());
  RecordProperty("max_energy_drift_j", sci(worst));
  // The run's own audit closes the same balance: ΔKE + ΔU + ∫νᵀDν dt (= 0 here) ≈ 0.
  const EnergyAudit& a = tr.result.audit;
  EXPECT_EQ(a.dissipated_j, 0.0);
  EXPECT_NEAR(a.kinetic_rigid_change_j + a.kinetic_added_change_j + a.potential_change_j, 0.0, 1e-6 * tr.e.front());
  // and the motion is far from trivial: energy moves between kinetic and potential
  const auto [kmin, kmax] = std::minmax_element(tr.ke.begin(), tr.ke.end());
  EXPECT_GT(*kmax - *kmin, 5000.0);
}

TEST_P(RovConservation, MechanicalEnergyNeverIncreasesWithThePapersDamping) {
  // τ = 0 and the paper's D (positive definite): d/dt E = −νᵀDν ≤ 0, checked between consecutive
  // output samples (every 20 ms for 20 s). Tolerance 1e-5 J per interval (integration noise; the
  // conservative run drifts by < 1e-6 J per 20 ms). The energy also drops substantially.
  RovSpec spec;
  spec.tau.setZero();
  spec.params.coriolis = GetParam();
  const EnergyTrace tr = trace_energy(spec, 20.0, 1e-10);
  ASSERT_EQ(tr.result.status, RunStatus::time_limit) << tr.result.message;
  for (size_t k = 1; k < tr.e.size(); ++k) EXPECT_LE(tr.e[k], tr.e[k - 1] + 1e-5) << "t = " << tr.t[k];
  EXPECT_LT(tr.e.back(), tr.e.front() - 1000.0);
  // Energy audit of the same run: ΔKE + ΔU + ∫νᵀDν dt = work = 0.
  const EnergyAudit& a = tr.result.audit;
  EXPECT_GT(a.dissipated_j, 0.0);
  EXPECT_NEAR(a.kinetic_rigid_change_j + a.kinetic_added_change_j + a.potential_change_j + a.dissipated_j, 0.0,
              1e-6 * tr.e.front());
}

INSTANTIATE_TEST_SUITE_P(Rov, RovConservation, ::testing::Values(CoriolisModel::full, CoriolisModel::rigid_body),
                         [](const ::testing::TestParamInfo<CoriolisModel>& i) {
                           return i.param == CoriolisModel::full ? std::string("full") : std::string("rigid_body");
                         });

// The paper's set-up: RovSpec defaults, stop when the vehicle has risen 4 m.
struct PaperRun {
  RunResult result;
  double max_abs_pitch = 0, min_r33 = 1, max_quat_norm_error = 0;
  bool finite = true;
};

PaperRun paper_run(double tau_x, double tol) {
  RunSpec spec;
  spec.robot = RobotKind::rov;
  spec.rov.tau[0] = tau_x;
  spec.stop.metric = DistanceMetric::rise;
  spec.stop.distance_m = 4.0;
  spec.solver.rtol = spec.solver.atol = tol;
  spec.output.rate_hz = 50;
  PaperRun pr;
  RunHooks hooks;
  hooks.on_sample = [&](const Sample& s, const double* x) {
    for (int i = 0; i < 13; ++i) pr.finite = pr.finite && std::isfinite(x[i]);
    const Eigen::Vector4d q(x[3], x[4], x[5], x[6]);
    pr.max_quat_norm_error = std::max(pr.max_quat_norm_error, std::abs(q.norm() - 1));
    pr.min_r33 = std::min(pr.min_r33, rotation_from_quaternion(q)(2, 2));  // cos φ cos θ
    pr.max_abs_pitch = std::max(pr.max_abs_pitch, std::abs(s.pitch_rad));
  };
  pr.result = simulate(spec, hooks);
  return pr;
}

TEST(RovPaper, EnergyRatioAndAbsoluteEnergies) {
  // model-notes §2, the reading that reproduces the paper: E(8000 N)/E(2000 N) = 3.694 ± 0.002
  // (paper: 8.3389e5 / 2.2574e5 = 3.6940; independent implementation 3.6947), physical energies
  // E(2000) ≈ 5.64 kJ and E(8000) ≈ 20.8 kJ (tolerance 0.5 %, the notes' rounding). The vehicle
  // pitches over through ±90° before it has risen 4 m: the quaternion kinematics must carry it
  // through (run completed, every sampled state finite, quaternion still unit, body z axis
  // pointing up at some time, pitch reaching near ±90°). rtol 1e-10: energies to ~1e-8.
  const PaperRun lo = paper_run(2000, 1e-10), hi = paper_run(8000, 1e-10);
  for (const PaperRun* r : {&lo, &hi}) {
    ASSERT_EQ(r->result.status, RunStatus::completed) << r->result.message;
    EXPECT_TRUE(r->result.reached);
    EXPECT_NEAR(r->result.distance_m, 4.0, 1e-9);
    EXPECT_TRUE(r->finite);
    EXPECT_LT(r->max_quat_norm_error, 1e-6);
    EXPECT_LT(r->min_r33, -0.9);                // turned over beyond 90° from level
    EXPECT_GT(r->max_abs_pitch, 80.0 * kDeg);   // sampled pitch passes close to ±90°
    EXPECT_LT(r->result.audit.residual, 1e-6);  // energy balance (acceptance criterion 7)
    ASSERT_TRUE(r->result.cot.has_value());
    EXPECT_NEAR(r->result.energy_j / *r->result.cot, 3184.0 * kGravity * 4.0,
                1e-12 * 3184.0 * kGravity * 4.0);  // COT = E/(m g d)
  }
  const double ratio = hi.result.energy_j / lo.result.energy_j;
  EXPECT_NEAR(ratio, 3.694, 0.002);
  EXPECT_NEAR(lo.result.energy_j, 5640.0, 0.005 * 5640.0);
  EXPECT_NEAR(hi.result.energy_j, 20800.0, 0.005 * 20800.0);
  RecordProperty("energy_ratio", sci(ratio));
  RecordProperty("energy_2000_j", sci(lo.result.energy_j));
  RecordProperty("energy_8000_j", sci(hi.result.energy_j));
  RecordProperty("residual_2000", sci(lo.result.audit.residual));
}

TEST(RovPaper, EnergyBalanceComponents) {
  // The audit's parts add up as documented in run_result.hpp: the residual is
  // |work − (ΔKE_rigid + ΔKE_added + ΔU + dissipated)| / max(∫|P| dt, |ΔKE| + |ΔU| + |dissipated|)
  // (definition, run_result.hpp; rounding only), and
  // the dissipated energy is positive (D positive definite).
  const RunResult r = paper_run(2000, 1e-8).result;
  ASSERT_EQ(r.status, RunStatus::completed);
  const EnergyAudit& a = r.audit;
  EXPECT_NEAR(a.actuator_work_j, r.energy_j, 1e-12 * r.energy_j);
  EXPECT_GT(a.dissipated_j, 0.0);
  const double bal = a.kinetic_rigid_change_j + a.kinetic_added_change_j + a.potential_change_j + a.dissipated_j;
  // ΔKE (with M incl. added mass) = kinetic_rigid_change_j + kinetic_added_change_j.
  const double scale = std::max({r.energy_abs_j, std::abs(a.kinetic_rigid_change_j + a.kinetic_added_change_j) +
                                                     std::abs(a.potential_change_j) + std::abs(a.dissipated_j)});
  EXPECT_NEAR(a.residual, std::abs(a.actuator_work_j - bal) / scale, 1e-12);
  EXPECT_LT(a.residual, 1e-5);  // rtol 1e-8
}

}  // namespace
}  // namespace eelab
