// Tests of sim/dense_maxima (through the run driver): the maxima of the speed and the forward
// speed are located on the dense output, between the solver's steps.
//
// The analytic case: a point in the plane pulled to the origin by a linear spring,
//   ẍ = −ω² x, ÿ = −ω² y,  x(0) = A, y(0) = 0, ẋ(0) = 0, ẏ(0) = Bω,
// whose solution is the ellipse x = A cos ωt, y = B sin ωt (substitute: ẍ = −ω²A cos ωt = −ω²x,
// likewise y; the initial values match). Hence
//   |v|² = ω²(A² sin² ωt + B² cos² ωt) = ω²(B² + (A² − B²) sin² ωt),
// so for A > B the speed's maximum is Aω, reached at ωt = π/2 + kπ; and the forward speed,
// defined here as ẋ = −Aω sin ωt, has its maximum Aω at ωt = 3π/2 + 2kπ. With ω = 1.3 rad/s the
// first maxima are at t = 1.2083 s and 3.6249 s, which no step end hits exactly: the maximum over
// step ends lies up to |m''| h²/8 below (h the step; ~1e-5 m/s here at 1e-10), the dense-output
// maximum within the integration error.
//
// Tolerance 5e-8 m/s (2e-8 relative to Aω = 2.6 m/s): the located maximum is the maximum of the
// interpolant, which differs from the closed form by the solution's global error; at
// rtol = atol = 1e-10 over these 10 s (2 periods) that is 2.4e-8 m for bdf, below 1e-8 for adams
// and rk45 (checked below on the final state against the closed form, at the same 5e-8). The
// maximum over step ends misses by 8e-7 to 1.4e-5 m/s here (measured with the search switched off),
// so the test tells the two apart.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/simulate.hpp"

namespace eelab {
namespace {

constexpr double kA = 2.0, kB = 0.5, kOmega = 1.3;

class Ellipse final : public RobotSystem {
 public:
  int state_size() const override { return 4; }
  int quadrature_size() const override { return kBreakdown + 1; }
  bool rhs(double, const double* x, double* xdot) override {
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = -kOmega * kOmega * x[0];
    xdot[3] = -kOmega * kOmega * x[1];
    return true;
  }
  bool quadrature_rhs(double, const double* x, double* qdot) override {
    for (int i = 0; i < quadrature_size(); ++i) qdot[i] = 0.0;
    qdot[kPath] = std::hypot(x[2], x[3]);
    return true;
  }
  void initial_state(double* x) const override {
    x[0] = kA;
    x[1] = 0.0;
    x[2] = 0.0;
    x[3] = kB * kOmega;
  }
  double mass_kg() const override { return 1.0; }
  int breakdown_size() const override { return 1; }
  Eigen::Vector3d position(const double* x) const override { return {x[0], x[1], 0.0}; }
  Eigen::Vector3d attitude(const double*) const override { return Eigen::Vector3d::Zero(); }
  double speed(const double* x) const override { return std::hypot(x[2], x[3]); }
  double forward_speed(const double* x) const override { return x[2]; }
  double power(double, const double*) override { return 0.0; }
  void apply(double, const InputEvent&) override {}
  EnergyAudit audit(const double*, const double*, const double*) override { return {}; }
};

SolverSettings tight(SolverMethod m) {
  SolverSettings s;
  s.method = m;
  s.rtol = s.atol = 1e-10;
  return s;
}

OutputSpec no_samples() {
  OutputSpec o;
  o.rate_hz = 0.0;  // no grid samples: the maxima can only come from the steps and the dense output
  return o;
}

class DenseMaximaMethod : public ::testing::TestWithParam<SolverMethod> {};

TEST_P(DenseMaximaMethod, SpeedMaximaOfTheEllipseAreTheClosedForm) {
  StopSpec stop;
  stop.distance_m = 1e6;  // never reached: the run ends at the time limit
  stop.max_time_s = 10.0;
  Ellipse sys;
  const RunResult r = simulate(sys, stop, tight(GetParam()), no_samples());
  ASSERT_EQ(r.status, RunStatus::time_limit) << r.message;
  // The integration error, against the closed form at T = 10 s.
  EXPECT_NEAR(r.final_sample.x_m, kA * std::cos(kOmega * 10.0), 5e-8);
  EXPECT_NEAR(r.final_sample.y_m, kB * std::sin(kOmega * 10.0), 5e-8);
  EXPECT_NEAR(r.max_speed_m_s, kA * kOmega, 5e-8);
  EXPECT_NEAR(r.max_forward_speed_m_s, kA * kOmega, 5e-8);
}

TEST_P(DenseMaximaMethod, RunEndingBeforeTheMaximumKeepsTheSpeedAtTheEnd) {
  // Stop at t* = 1 s (ωt* = 1.3 < π/2): the distance from the start, |p(t) − p(0)|² =
  // A²(1 − cos ωt)² + B² sin² ωt, grows on (0, π/ω), so it is first reached at t*; the speed grows
  // on (0, π/(2ω)), so its maximum over the run is the speed at t*, ω sqrt(B² + (A² − B²) sin² ωt*),
  // not the larger speeds of the step that overshoots t*. ẋ = −Aω sin ωt < 0 on (0, t*]: the
  // forward speed's maximum is ẋ(0) = 0 (exactly: the start is counted as given). Tolerances as
  // above (5e-8; the run is 1 s, so its error is smaller), the time to 1e-8 s.
  const double ts = 1.0, c = std::cos(kOmega * ts), s = std::sin(kOmega * ts);
  StopSpec stop;
  stop.distance_m = std::sqrt(kA * kA * (1 - c) * (1 - c) + kB * kB * s * s);
  stop.max_time_s = 10.0;
  Ellipse sys;
  const RunResult r = simulate(sys, stop, tight(GetParam()), no_samples());
  ASSERT_EQ(r.status, RunStatus::completed) << r.message;
  EXPECT_NEAR(r.time_s, ts, 1e-8);
  EXPECT_NEAR(r.max_speed_m_s, kOmega * std::sqrt(kB * kB + (kA * kA - kB * kB) * s * s), 5e-8);
  EXPECT_NEAR(r.max_forward_speed_m_s, 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Methods, DenseMaximaMethod,
                         ::testing::Values(SolverMethod::bdf, SolverMethod::adams, SolverMethod::rk45,
                                           SolverMethod::radau),
                         [](const ::testing::TestParamInfo<SolverMethod>& i) { return to_string(i.param); });

}  // namespace
}  // namespace eelab
