// Tests of models/gait: the joint reference of the general sinusoidal gait (paper eq. 19),
//   φ*_i(t) = α g(i,n) sin(ω t + (i−1) δ) + γ ,  g = 1 (lateral), g = (n−i)/(n+1) (eel).
// Expected values are the paper's formula evaluated here independently, and finite differences.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "models/gait.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::kDeg;

GaitParams make_gait(GaitPattern pattern, double alpha_deg, double omega_deg_s, double delta_deg, double gamma_deg) {
  GaitParams g;
  g.pattern = pattern;
  g.alpha_rad = alpha_deg * kDeg;
  g.omega_rad_s = omega_deg_s * kDeg;
  g.delta_rad = delta_deg * kDeg;
  g.gamma_rad = gamma_deg * kDeg;
  return g;
}

TEST(GaitProfile, LateralUndulationIsOneForEveryJoint) {
  // Paper eq. 19: lateral undulation has g(i,n) = 1 (exact).
  for (int n : {2, 3, 5, 10, 20}) {
    const Eigen::VectorXd g = gait_profile(make_gait(GaitPattern::lateral, 30, 120, 40, 0), n);
    ASSERT_EQ(g.size(), n - 1);
    for (int k = 0; k < n - 1; ++k) EXPECT_EQ(g[k], 1.0) << "n = " << n << ", joint " << k + 1;
  }
}

TEST(GaitProfile, EelLikeDecreasesTowardsTheHead) {
  // Paper eq. 19: eel-like motion has g(i,n) = (n−i)/(n+1), i = 1..n−1 (exact rational values).
  for (int n : {2, 3, 5, 10, 20}) {
    const Eigen::VectorXd g = gait_profile(make_gait(GaitPattern::eel, 30, 120, 40, 0), n);
    ASSERT_EQ(g.size(), n - 1);
    for (int i = 1; i <= n - 1; ++i) EXPECT_DOUBLE_EQ(g[i - 1], double(n - i) / double(n + 1)) << "n = " << n;
  }
  // n = 5: 4/6, 3/6, 2/6, 1/6 — the largest amplitude at the tail joint (i = 1).
  const Eigen::VectorXd g5 = gait_profile(make_gait(GaitPattern::eel, 30, 120, 40, 0), 5);
  EXPECT_DOUBLE_EQ(g5[0], 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(g5[3], 1.0 / 6.0);
}

TEST(GaitProfile, CustomProfileIsUsedAndValidated) {
  GaitParams g = make_gait(GaitPattern::custom, 30, 120, 40, 0);
  g.profile = {0.25, 0.5, 1.0, 2.0};
  const Eigen::VectorXd p = gait_profile(g, 5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(p[k], g.profile[k]);
  EXPECT_THROW(gait_profile(g, 4), std::invalid_argument);  // needs n−1 = 3 values, has 4
  EXPECT_THROW(Gait(g, 6), std::invalid_argument);
}

TEST(Gait, ReferenceMatchesTheFormula) {
  // φ*_i(t) = α g sin(ωt + (i−1)δ) + γ and its analytic derivatives, evaluated independently here.
  // Tolerance 1e-14 (a few rounding errors on O(1) values).
  for (auto pattern : {GaitPattern::lateral, GaitPattern::eel}) {
    const int n = 7;
    const GaitParams p = make_gait(pattern, 35, 90, 50, -3);
    const Gait gait(p, n);
    ASSERT_EQ(gait.joints(), n - 1);
    Eigen::VectorXd phi(n - 1), phid(n - 1), phidd(n - 1);
    for (double t : {0.0, 0.37, 2.5, 11.0}) {
      gait.reference(t, phi, phid, phidd);
      for (int i = 1; i <= n - 1; ++i) {
        const double g = pattern == GaitPattern::lateral ? 1.0 : double(n - i) / (n + 1);
        const double arg = p.omega_rad_s * t + (i - 1) * p.delta_rad;
        EXPECT_NEAR(phi[i - 1], p.alpha_rad * g * std::sin(arg) + p.gamma_rad, 1e-14);
        EXPECT_NEAR(phid[i - 1], p.alpha_rad * g * p.omega_rad_s * std::cos(arg), 1e-14);
        EXPECT_NEAR(phidd[i - 1], -p.alpha_rad * g * p.omega_rad_s * p.omega_rad_s * std::sin(arg), 1e-14);
      }
    }
  }
}

TEST(Gait, RatesMatchFiniteDifferences) {
  // φ̇* and φ̈* against central differences of φ* and φ̇* (h = 1e-5 s: truncation ~ α ω³ h²/6 ≈ 1e-10,
  // rounding ~ 1e-16/h ≈ 1e-11). Tolerance 1e-8.
  const double h = 1e-5;
  for (auto pattern : {GaitPattern::lateral, GaitPattern::eel}) {
    const int n = 10;
    const Gait gait(make_gait(pattern, 30, 120, 40, 5), n);
    Eigen::VectorXd p0(n - 1), d0(n - 1), a0(n - 1), pp(n - 1), dp(n - 1), ap(n - 1), pm(n - 1), dm(n - 1), am(n - 1);
    for (double t : {0.0, 0.8, 3.3}) {
      gait.reference(t, p0, d0, a0);
      gait.reference(t + h, pp, dp, ap);
      gait.reference(t - h, pm, dm, am);
      const Eigen::VectorXd fd1 = (pp - pm) / (2 * h), fd2 = (dp - dm) / (2 * h);
      EXPECT_LT((fd1 - d0).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
      EXPECT_LT((fd2 - a0).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
    }
  }
}

TEST(Gait, PeriodAndPeriodicity) {
  // T = 2π/ω (ω = 120°/s gives T = 3 s exactly in exact arithmetic); φ*(t + T) = φ*(t).
  const Gait gait(make_gait(GaitPattern::lateral, 30, 120, 40, 0), 5);
  EXPECT_NEAR(gait.period_s(), 3.0, 1e-14);
  Eigen::VectorXd a(4), b(4), c(4), a2(4), b2(4), c2(4);
  gait.reference(1.1, a, b, c);
  gait.reference(1.1 + gait.period_s(), a2, b2, c2);
  EXPECT_LT((a - a2).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((b - b2).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Gait, PhaseOffsetBetweenNeighbouringJoints) {
  // Lateral undulation: joint i+1 leads joint i by the phase δ, φ*_{i+1}(t) = φ*_i(t + δ/ω) (from eq. 19).
  const GaitParams p = make_gait(GaitPattern::lateral, 30, 120, 40, 0);
  const Gait gait(p, 6);
  Eigen::VectorXd a(5), b(5), c(5), a2(5), b2(5), c2(5);
  const double t = 0.9, lag = p.delta_rad / p.omega_rad_s;
  gait.reference(t, a, b, c);
  gait.reference(t + lag, a2, b2, c2);
  for (int k = 0; k + 1 < 5; ++k) EXPECT_NEAR(a[k + 1], a2[k], 1e-14);
}

}  // namespace
}  // namespace eelab
