// Tests of sim/simulate, the run driver: distance metrics and the stop event, time limits,
// divergence, cancellation, the output-sample observer and the gait-cycle energy. Exact answers
// come from a custom RobotSystem with an analytic solution (uniform acceleration); the robot
// runs check invariants (first crossing, triangle inequality, identities between the energy
// integrals, Simpson's rule on the sampled power) and agreement between independent runs.

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/simulate.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::sci;

// Uniform acceleration along x from rest: x = ½ a t², v = a t. "Thrust" F = m a, so the actuator
// power is P = F v and E(t) = ½ m (a t)² (work-energy theorem). The distance d is reached at
// t* = sqrt(2 d / a). Optionally the right-hand side fails (NaN) after t_fail.
class Ballistic final : public RobotSystem {
 public:
  explicit Ballistic(double a, double mass = 2.0, double t_fail = std::numeric_limits<double>::infinity())
      : a_(a), m_(mass), t_fail_(t_fail) {}
  int state_size() const override { return 2; }
  int quadrature_size() const override { return kBreakdown + 1; }
  bool rhs(double t, const double* x, double* xdot) override {
    if (t > t_fail_) {
      xdot[0] = xdot[1] = std::nan("");
      return false;
    }
    xdot[0] = x[1];
    xdot[1] = a_;
    return true;
  }
  bool quadrature_rhs(double t, const double* x, double* qdot) override {
    const double p = power(t, x);
    qdot[kEnergy] = qdot[kBreakdown] = p;
    qdot[kEnergyAbs] = std::abs(p);
    qdot[kEnergyPos] = std::max(p, 0.0);
    qdot[kFluid] = 0.0;
    qdot[kPath] = std::abs(x[1]);
    return std::isfinite(p);
  }
  void initial_state(double* x) const override { x[0] = x[1] = 0.0; }
  double mass_kg() const override { return m_; }
  int breakdown_size() const override { return 1; }
  Eigen::Vector3d position(const double* x) const override { return {x[0], 0.0, 0.0}; }
  Eigen::Vector3d attitude(const double*) const override { return Eigen::Vector3d::Zero(); }
  double speed(const double* x) const override { return std::abs(x[1]); }
  double forward_speed(const double* x) const override { return x[1]; }
  double power(double, const double* x) override { return m_ * a_ * x[1]; }
  void apply(double, const InputEvent&) override {}  // nothing to change
  EnergyAudit audit(const double* x0, const double* x1, const double* q1) override {
    EnergyAudit r;
    r.actuator_work_j = q1[kEnergy];
    r.kinetic_rigid_change_j = 0.5 * m_ * (x1[1] * x1[1] - x0[1] * x0[1]);
    r.residual = std::abs(r.actuator_work_j - r.kinetic_rigid_change_j) / std::max(q1[kEnergyAbs], 1e-300);
    return r;
  }

 private:
  double a_, m_, t_fail_;
};

SolverSettings solver(SolverMethod m, double tol) {
  SolverSettings s;
  s.method = m;
  s.rtol = s.atol = tol;
  return s;
}

StopSpec stop_at(double d, DistanceMetric metric = DistanceMetric::euclidean, double max_time = 1000.0) {
  StopSpec s;
  s.distance_m = d;
  s.metric = metric;
  s.max_time_s = max_time;
  return s;
}

OutputSpec rate(double hz) {
  OutputSpec o;
  o.rate_hz = hz;
  return o;
}

RunSpec snake_run(int n, SolverMethod m, double tol, double rate_hz) {
  RunSpec r;
  r.robot = RobotKind::snake;
  r.snake.params.links = n;
  r.solver = solver(m, tol);
  r.output.rate_hz = rate_hz;
  return r;
}

const char* method_name(const ::testing::TestParamInfo<SolverMethod>& i) { return to_string(i.param); }

TEST(CoveredDistance, EveryMetric) {
  // p0 = (1, 2, 3), p1 = (4, 6, −9): Δ = (3, 4, −12); |Δ| = 13, x: 3, rise (NED, up = −z): 12,
  // horizontal |Δ_xy| = 5, path: the integrated path length passed in (exact arithmetic).
  const Eigen::Vector3d p0(1, 2, 3), p1(4, 6, -9);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::euclidean, p0, p1, 99.0), 13.0);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::x, p0, p1, 99.0), 3.0);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::rise, p0, p1, 99.0), 12.0);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::horizontal, p0, p1, 99.0), 5.0);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::path, p0, p1, 99.0), 99.0);
  EXPECT_DOUBLE_EQ(covered_distance(DistanceMetric::x, p1, p0, 0.0), -3.0);  // signed: backwards is negative
}

class DriverMethod : public ::testing::TestWithParam<SolverMethod> {};

TEST_P(DriverMethod, AnalyticRunEndsExactlyAtTheEvent) {
  // x = ½ a t² with a = 2.5 m/s² and m = 2 kg reaches 4 m at t* = sqrt(2d/a) = sqrt(3.2) s;
  // E(t*) = ½ m (a t*)² = m a d = 20 J; COT = E/(m g d). Every quantity below is that analytic
  // solution; the integration error at rtol 1e-10 is ~1e-10 and the event is located on the dense
  // output to ~1e-15 s. Tolerances 1e-9 (1e-8 for derived means).
  const double a = 2.5, m = 2.0, ts = std::sqrt(3.2);
  Ballistic sys(a, m);
  const RunResult r = simulate(sys, stop_at(4.0), solver(GetParam(), 1e-10), rate(10));
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(r.message, "distance reached");
  EXPECT_NEAR(r.time_s, ts, 1e-9);
  EXPECT_NEAR(r.distance_m, 4.0, 1e-9);
  EXPECT_NEAR(r.energy_j, 20.0, 1e-9);
  EXPECT_NEAR(r.energy_abs_j, 20.0, 1e-9);
  EXPECT_NEAR(r.energy_positive_j, 20.0, 1e-9);
  ASSERT_TRUE(r.cot.has_value());
  EXPECT_NEAR(*r.cot, 20.0 / (m * kGravity * 4.0), 1e-10);
  EXPECT_NEAR(r.mean_power_w, 20.0 / ts, 1e-8);   // E / t
  EXPECT_NEAR(r.mean_speed_m_s, 4.0 / ts, 1e-8);  // d / t
  EXPECT_NEAR(r.max_speed_m_s, a * ts, 1e-8);
  EXPECT_NEAR(r.max_forward_speed_m_s, a * ts, 1e-8);
  ASSERT_EQ(r.breakdown_energy_j.size(), 1u);
  EXPECT_NEAR(r.breakdown_energy_j[0], 20.0, 1e-9);
  EXPECT_LT(r.audit.residual, 1e-9);
  EXPECT_FALSE(r.cycle_energy_j.has_value());  // no gait cycle
  // Samples at exact multiples of 0.1 s (t = 0, ..., 1.7) with the analytic values, plus the end point.
  ASSERT_EQ(r.samples.size(), 19u);
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const Sample& s = r.samples[k];
    const double t = k < 18 ? k * 0.1 : ts;
    EXPECT_NEAR(s.t_s, t, 1e-9);
    EXPECT_NEAR(s.x_m, 0.5 * a * t * t, 1e-9);
    EXPECT_NEAR(s.energy_j, 0.5 * m * a * a * t * t, 1e-9);
    EXPECT_NEAR(s.power_w, m * a * a * t, 1e-9);
    EXPECT_NEAR(s.speed_m_s, a * t, 1e-9);
  }
}

TEST_P(DriverMethod, InjectedNanGivesStatusDiverged) {
  // The right-hand side returns NaN (and false) after t = 0.3 s: the run must end as diverged, with
  // a message, at the last good state (t ≤ 0.3), with finite outputs; no crash, no exception.
  Ballistic sys(2.0, 2.0, 0.3);
  const RunResult r = simulate(sys, stop_at(4.0), solver(GetParam(), 1e-8), rate(50));
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LE(r.time_s, 0.3 + 1e-12);
  EXPECT_TRUE(std::isfinite(r.energy_j));
  EXPECT_TRUE(std::isfinite(r.final_sample.x_m));
  EXPECT_NEAR(r.final_sample.x_m, r.time_s * r.time_s, 1e-8);  // the last good state is exact
  for (const Sample& s : r.samples) EXPECT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.energy_j)) << s.t_s;
}

TEST_P(DriverMethod, AbsurdSnakeParametersDiverge) {
  // Negative drag coefficients feed energy into the motion (v̇ ∝ +v|v|: finite-time blow-up). The
  // run ends as diverged with a message (state non-finite/unbounded or solver failure).
  RunSpec spec = snake_run(5, GetParam(), 1e-8, 50);
  spec.snake.params.ct = -50;
  spec.snake.params.cn = -50;
  const RunResult r = simulate(spec);
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LT(r.time_s, spec.stop.max_time_s);
  EXPECT_TRUE(std::isfinite(r.final_sample.x_m) && std::isfinite(r.energy_j));
}

TEST_P(DriverMethod, TimeLimitEndsTheRunAtMaxTime) {
  // max_time_s shorter than the time to 4 m (7.6 s for n = 10): status time_limit at exactly
  // max_time_s, with the final sample there and the distance covered so far.
  RunSpec spec = snake_run(10, GetParam(), 1e-8, 50);
  spec.stop.max_time_s = 1.234;
  const RunResult r = simulate(spec);
  ASSERT_EQ(r.status, RunStatus::time_limit) << r.message;
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(r.time_s, 1.234);
  EXPECT_EQ(r.final_sample.t_s, 1.234);
  EXPECT_EQ(r.samples.back().t_s, 1.234);
  EXPECT_GT(r.distance_m, 0.0);
  EXPECT_LT(r.distance_m, 4.0);
  EXPECT_NEAR(r.distance_m, std::hypot(r.final_sample.x_m, r.final_sample.y_m), 1e-12);
}

TEST_P(DriverMethod, DistanceReachedJustAfterMaxTimeIsATimeLimit) {
  // The distance is reached at t4; with max_time_s = t4 − 1e-5 s the run must end as time_limit at
  // max_time_s. (rk45 steps past t_stop; before the fix in simulate.cpp such a run reported
  // "completed" at t4 > max_time_s.) t4 comes from an identical run without the limit.
  RunSpec spec = snake_run(10, GetParam(), 1e-6, 0);
  const RunResult full = simulate(spec);
  ASSERT_EQ(full.status, RunStatus::completed);
  spec.stop.max_time_s = full.time_s - 1e-5;
  const RunResult r = simulate(spec);
  EXPECT_EQ(r.status, RunStatus::time_limit);
  EXPECT_EQ(r.time_s, spec.stop.max_time_s);
  EXPECT_LT(r.distance_m, 4.0);
}

TEST_P(DriverMethod, CancellationGivesStatusCancelled) {
  // RunHooks::cancel, set from the sample hook once t ≥ 0.5 s: the run stops as cancelled within
  // one step, at a state it has computed (t ≥ 0.5, before the 7.6 s it would need for 4 m).
  std::atomic<bool> cancel{false};
  RunHooks hooks;
  hooks.cancel = &cancel;
  hooks.on_sample = [&](const Sample& s, const double*) {
    if (s.t_s >= 0.5) cancel = true;
  };
  const RunResult r = simulate(snake_run(10, GetParam(), 1e-8, 50), hooks);
  EXPECT_EQ(r.status, RunStatus::cancelled);
  EXPECT_EQ(r.message, "cancelled");
  EXPECT_FALSE(r.reached);
  EXPECT_GE(r.time_s, 0.5);
  EXPECT_LT(r.time_s, 1.0);
  EXPECT_TRUE(std::isfinite(r.energy_j));
  EXPECT_EQ(r.final_sample.t_s, r.time_s);
  // Cancelled before it started: ends at t = 0 with the initial state.
  std::atomic<bool> pre{true};
  RunHooks h2;
  h2.cancel = &pre;
  const RunResult r0 = simulate(snake_run(10, GetParam(), 1e-8, 50), h2);
  EXPECT_EQ(r0.status, RunStatus::cancelled);
  EXPECT_EQ(r0.time_s, 0.0);
  EXPECT_EQ(r0.energy_j, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Sim, DriverMethod,
                         ::testing::Values(SolverMethod::bdf, SolverMethod::rk45, SolverMethod::radau), method_name);

class StopMetric : public ::testing::TestWithParam<DistanceMetric> {};

TEST_P(StopMetric, SnakeEventIsLocatedExactly) {
  // The run ends on the first crossing of stop.distance_m, located by root finding on the dense
  // output: distance(t_end) = 4 m to 1e-9 m (acceptance criterion), recomputed independently from
  // the final CM for the geometric metrics; every earlier sample is short of 4 m.
  const DistanceMetric metric = GetParam();
  RunSpec spec = snake_run(10, SolverMethod::bdf, 1e-8, 50);
  spec.stop.metric = metric;
  const RunResult r = simulate(spec);
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  EXPECT_NEAR(r.distance_m, 4.0, 1e-9);
  const double x = r.final_sample.x_m, y = r.final_sample.y_m;
  if (metric == DistanceMetric::euclidean || metric == DistanceMetric::horizontal) {
    EXPECT_NEAR(std::hypot(x, y), 4.0, 1e-9);
  }
  if (metric == DistanceMetric::x) {
    EXPECT_NEAR(x, 4.0, 1e-9);
  }
  for (size_t k = 0; k + 1 < r.samples.size(); ++k) {
    EXPECT_LT(r.samples[k].distance_m, 4.0) << r.samples[k].t_s;
  }
  if (metric == DistanceMetric::path) {
    // path length ≥ displacement (triangle inequality) and non-decreasing, at every sample
    for (size_t k = 0; k < r.samples.size(); ++k) {
      const Sample& s = r.samples[k];
      EXPECT_GE(s.distance_m, std::hypot(s.x_m, s.y_m) - 1e-9) << s.t_s;
      if (k > 0) {
        EXPECT_GE(s.distance_m, r.samples[k - 1].distance_m) << s.t_s;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sim, StopMetric,
                         ::testing::Values(DistanceMetric::euclidean, DistanceMetric::x, DistanceMetric::horizontal,
                                           DistanceMetric::path),
                         [](const ::testing::TestParamInfo<DistanceMetric>& i) {
                           return std::string(to_string(i.param));
                         });

TEST(StopRules, RovRiseEventIsLocatedExactly) {
  // The paper's ROV set-up (2000 N, ν(0) = [0, 0, −2, 0, 0, 0]) stops when it has risen 4 m:
  // z(t_end) = −4 m (NED) to 1e-9 m, and every earlier sample has risen less.
  RunSpec spec;
  spec.robot = RobotKind::rov;
  spec.stop.metric = DistanceMetric::rise;
  spec.solver = solver(SolverMethod::bdf, 1e-8);
  spec.output.rate_hz = 50;
  const RunResult r = simulate(spec);
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  EXPECT_NEAR(r.final_sample.z_m, -4.0, 1e-9);
  EXPECT_NEAR(r.distance_m, 4.0, 1e-9);
  for (size_t k = 0; k + 1 < r.samples.size(); ++k) EXPECT_GT(r.samples[k].z_m, -4.0) << r.samples[k].t_s;
}

// ---- observer -------------------------------------------------------------------------------

TEST(Observer, SamplesAreOnTheOutputGridFromZeroToTheEnd) {
  // Samples at exact multiples of 1/rate_hz (independent of the solver's steps), the first at t = 0
  // with the initial state, the last at t_end equal to the final sample; bdf and rk45 at rtol 1e-10
  // give the same sample times and agree on the sampled values to 1e-7 (each is accurate to ~1e-9).
  const double hz = 40.0;
  const RunResult b = simulate(snake_run(10, SolverMethod::bdf, 1e-10, hz));
  const RunResult k = simulate(snake_run(10, SolverMethod::rk45, 1e-10, hz));
  ASSERT_EQ(b.status, RunStatus::completed);
  ASSERT_EQ(k.status, RunStatus::completed);
  for (const RunResult* r : {&b, &k}) {
    const auto& s = r->samples;
    const size_t grid = static_cast<size_t>(std::floor(r->time_s * hz)) + 1;  // k/hz ≤ t_end
    ASSERT_EQ(s.size(), grid + 1);                                            // plus the end point
    for (size_t j = 0; j < grid; ++j) EXPECT_NEAR(s[j].t_s, j / hz, 1e-12 * (1 + j)) << j;
    EXPECT_EQ(s.front().t_s, 0.0);
    EXPECT_EQ(s.front().x_m, 0.0);
    EXPECT_EQ(s.front().y_m, 0.0);
    EXPECT_EQ(s.front().energy_j, 0.0);
    EXPECT_EQ(s.front().distance_m, 0.0);
    EXPECT_EQ(s.back().t_s, r->time_s);
    EXPECT_EQ(s.back().x_m, r->final_sample.x_m);
    EXPECT_EQ(s.back().energy_j, r->energy_j);
    for (const Sample& x : s) EXPECT_LE(x.speed_m_s, r->max_speed_m_s);
  }
  ASSERT_EQ(b.samples.size(), k.samples.size());
  const double escale = std::abs(b.energy_j);
  double worst_pos = 0, worst_e = 0;
  for (size_t j = 0; j + 1 < b.samples.size(); ++j) {
    EXPECT_EQ(b.samples[j].t_s, k.samples[j].t_s);
    worst_pos = std::max(
        {worst_pos, std::abs(b.samples[j].x_m - k.samples[j].x_m), std::abs(b.samples[j].y_m - k.samples[j].y_m)});
    worst_e = std::max(worst_e, std::abs(b.samples[j].energy_j - k.samples[j].energy_j));
  }
  EXPECT_LT(worst_pos, 1e-7);
  EXPECT_LT(worst_e, 1e-7 * escale);
  RecordProperty("bdf_rk45_max_sample_position_diff_m", sci(worst_pos));
  RecordProperty("bdf_rk45_max_sample_energy_diff_j", sci(worst_e));
}

TEST(Observer, SampledEnergyIsTheIntegralOfTheSampledPower) {
  // E(t) − E(t0) = ∫ P dt from t0: composite Simpson's rule on the sampled power (100 Hz)
  // reproduces the sampled energy increments at every even sample. t0 = 0.1 s skips the start-up
  // transient: the fast PD mode (≈ −3.4e3 s⁻¹, model-notes §1) is excited at t = 0 and decays
  // within ~2 ms, which 100 Hz samples cannot resolve (from t = 0 Simpson is off by a constant
  // 1.6e-3 J). Simpson's error afterwards ≈ h⁴/180 · t · max|P⁗| ≈ 1e-8/180 · 7.5 · ~1e3 ≈ 4e-7 J;
  // tolerance 1e-5 J on E ≈ 20 J. Identities of the three energy integrals at the end:
  // E_abs = 2 E_pos − E (since |P| = 2 max(P, 0) − P), E_abs ≥ |E| (tolerance 1e-7 · E_abs).
  const double hz = 100.0, h = 1.0 / hz;
  const RunResult r = simulate(snake_run(10, SolverMethod::bdf, 1e-10, hz));
  ASSERT_EQ(r.status, RunStatus::completed);
  const auto& s = r.samples;
  const size_t j0 = 10;  // t0 = 0.1 s
  ASSERT_NEAR(s[j0].t_s, 0.1, 1e-12);
  double integral = 0, worst = 0;
  for (size_t j = j0 + 2; j + 1 < s.size(); j += 2) {
    integral += h / 3 * (s[j - 2].power_w + 4 * s[j - 1].power_w + s[j].power_w);
    worst = std::max(worst, std::abs(integral - (s[j].energy_j - s[j0].energy_j)));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(s[s.size() - 2].energy_j - s[j0].energy_j, 10.0);  // a substantial integral
  RecordProperty("simpson_max_diff_j", sci(worst));
  EXPECT_NEAR(r.energy_abs_j, 2 * r.energy_positive_j - r.energy_j, 1e-7 * r.energy_abs_j);
  EXPECT_GE(r.energy_abs_j, std::abs(r.energy_j));
  EXPECT_GE(r.energy_positive_j, std::max(r.energy_j, 0.0));
}

TEST(Observer, HookSeesEverySampleAndRateZeroMeansNoSamples) {
  // on_sample is called once per sample (with the state), also when samples are not kept; with
  // rate_hz = 0 there is no time series at all. Bookkeeping, exact.
  RunHooks hooks;
  std::vector<double> times;
  hooks.on_sample = [&](const Sample& s, const double* x) {
    times.push_back(s.t_s);
    EXPECT_EQ(x[10], s.x_m);  // n = 10: p_x is state 10
  };
  hooks.keep_samples = false;
  RunSpec spec = snake_run(10, SolverMethod::bdf, 1e-8, 20);
  spec.stop.max_time_s = 1.0;
  const RunResult r = simulate(spec, hooks);
  EXPECT_TRUE(r.samples.empty());
  ASSERT_EQ(times.size(), 21u);  // 0, 0.05, ..., 1.0
  EXPECT_EQ(times.back(), 1.0);
  spec.output.rate_hz = 0;
  times.clear();
  const RunResult r0 = simulate(spec, hooks);
  EXPECT_TRUE(r0.samples.empty());
  EXPECT_TRUE(times.empty());
  EXPECT_EQ(r0.status, RunStatus::time_limit);
}

// ---- gait-cycle energy ---------------------------------------------------------------------

TEST(CycleEnergy, IsTheEnergyOfTheLastFullGaitCycle) {
  // n = 10, default gait: T = 2π/ω = 3 s, the run ends at ≈ 7.6 s, so the last full cycle is
  // [T, 2T]: cycle_energy_j = E(2T) − E(T), cycle_power_w = that / T.
  // (a) samples on a grid that contains T and 2T (rate 10/T): same interpolant, tolerance 1e-9 J;
  // (b) two independent runs stopped by max_time_s = T and 2T: E(2T) − E(T) from their energies,
  //     each accurate to ~1e-9 relative at rtol 1e-10; tolerance 1e-7 relative.
  RunSpec spec = snake_run(10, SolverMethod::bdf, 1e-10, 0);
  const double T = 2 * 3.14159265358979323846 / (120 * 3.14159265358979323846 / 180);
  spec.output.rate_hz = 10.0 / T;
  const RunResult r = simulate(spec);
  ASSERT_EQ(r.status, RunStatus::completed);
  ASSERT_GT(r.time_s, 2 * T);
  ASSERT_LT(r.time_s, 3 * T);
  ASSERT_TRUE(r.cycle_energy_j.has_value());
  ASSERT_TRUE(r.cycle_power_w.has_value());
  ASSERT_GT(r.samples.size(), 21u);
  EXPECT_NEAR(r.samples[10].t_s, T, 1e-12);
  EXPECT_NEAR(r.samples[20].t_s, 2 * T, 1e-12);
  EXPECT_NEAR(*r.cycle_energy_j, r.samples[20].energy_j - r.samples[10].energy_j, 1e-9);
  EXPECT_NEAR(*r.cycle_power_w, *r.cycle_energy_j / T, 1e-12);

  spec.output.rate_hz = 0;
  spec.stop.max_time_s = T;
  const RunResult r1 = simulate(spec);
  spec.stop.max_time_s = 2 * T;
  const RunResult r2 = simulate(spec);
  ASSERT_EQ(r1.status, RunStatus::time_limit);
  ASSERT_EQ(r2.status, RunStatus::time_limit);
  const double independent = r2.energy_j - r1.energy_j;
  EXPECT_NEAR(*r.cycle_energy_j, independent, 1e-7 * std::abs(independent));
  RecordProperty("cycle_energy_j", sci(*r.cycle_energy_j));
  // r2 ends exactly on the boundary 2T: its own last full cycle is [T, 2T] as well.
  ASSERT_TRUE(r2.cycle_energy_j.has_value());
  EXPECT_NEAR(*r2.cycle_energy_j, independent, 1e-7 * std::abs(independent));
}

TEST(CycleEnergy, AbsentBeforeTheFirstFullCycle) {
  RunSpec spec = snake_run(5, SolverMethod::bdf, 1e-8, 0);
  spec.stop.max_time_s = 2.0;  // T = 3 s
  const RunResult r = simulate(spec);
  EXPECT_EQ(r.status, RunStatus::time_limit);
  EXPECT_FALSE(r.cycle_energy_j.has_value());
  EXPECT_FALSE(r.cycle_power_w.has_value());
}

}  // namespace
}  // namespace eelab
