// Tests of models/snake_articulated: the O(n) articulated-body recursion against the two other
// formulations of the same equations (model-notes §1), which share no code with it beyond the
// parameters: the closed form of the paper (SnakeModel, eq. 10-17) and the Newton-Euler assembly
// (newton_euler_accelerations, one dense (n+2)×(n+2) solve). The analytic cases of
// snake_model_test.cpp hold for the closed form, hence, through these agreements, for this one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "models/snake_articulated.hpp"
#include "models/snake_model.hpp"
#include "models/snake_newton_euler.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::sci;

SnakeParams params_for(int n, double vx, double vy) {
  SnakeParams p;
  p.links = n;
  p.current_m_s = {vx, vy};
  return p;
}

// ‖a − b‖∞ / max(‖b‖∞, 1): the relative difference of two acceleration vectors, with the scale of
// the accelerations (≥ 1 rad/s², m/s²) as the reference so that near-zero components do not
// turn rounding into a large relative error.
double rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1.0);
}

// Acceptance criterion of the agreement (issue 14 goal 3): 1e-12 relative, as defined by rel_diff.
constexpr double kTol = 1e-12;

TEST(SnakeArticulated, RejectsFewerThanTwoLinks) {
  EXPECT_THROW(SnakeArticulated(params_for(1, 0, 0)), std::invalid_argument);
}

struct Current {
  double vx, vy;
  const char* name;
};
constexpr Current kCurrents[] = {{0.0, 0.0, "still"}, {0.3, -0.2, "current"}};

TEST(SnakeArticulated, EqualsTheClosedFormOnRandomStatesForEveryNFrom2To200) {
  // Every n = 2..200, with and without current, 4 random states each (test::random_snake_state,
  // random torques u ∈ [−1, 1] N m; fixed seed per n).
  for (const Current& cur : kCurrents) {
    double worst = 0.0;
    int worst_n = 0;
    for (int n = 2; n <= 200; ++n) {
      const SnakeParams P = params_for(n, cur.vx, cur.vy);
      const SnakeModel cf(P);
      const SnakeArticulated aba(P);
      SnakeWorkspace ws(n);
      SnakeArticulatedWorkspace wa(n);
      std::mt19937 rng(7000u + static_cast<unsigned>(n));
      Eigen::VectorXd a_cf(n + 2), a_ab(n + 2);
      for (int trial = 0; trial < 4; ++trial) {
        const Eigen::VectorXd x = test::random_snake_state(n, rng), u = test::random_joint_torques(n, rng);
        cf.accelerations(x, u, ws, a_cf);
        aba.accelerations(x, u, wa, a_ab);
        ASSERT_TRUE(a_ab.allFinite()) << "n = " << n;
        const double e = rel_diff(a_ab, a_cf);
        if (e > worst) worst = e, worst_n = n;
        EXPECT_LT(e, kTol) << cur.name << ", n = " << n << ", trial " << trial;
      }
    }
    RecordProperty(std::string("worst_vs_closed_form_") + cur.name,
                   sci(worst, 3) + " at n = " + std::to_string(worst_n));
    std::cout << "articulated vs closed form (" << cur.name << "): worst " << sci(worst, 3) << " at n = " << worst_n
              << "\n";
  }
}

TEST(SnakeArticulated, EqualsNewtonEulerOnRandomStatesForEveryNFrom2To200) {
  // Every n = 2..200, one random state each, without current for even n and with it for odd n
  // (the Newton-Euler reference is O(n³) with dense diagonal matrices: ~0.1 s at n = 200).
  // The worst difference (6.6e-13, n = 192, GCC 12 -O3) is the reference's own rounding: the
  // closed form differs from Newton-Euler by as much there (6.9e-13) and from this recursion by
  // 1.3e-13.
  double worst[2] = {0.0, 0.0};
  int worst_n[2] = {0, 0};
  for (int n = 2; n <= 200; ++n) {
    const Current& cur = kCurrents[n % 2];
    const SnakeParams P = params_for(n, cur.vx, cur.vy);
    const SnakeArticulated aba(P);
    SnakeArticulatedWorkspace wa(n);
    std::mt19937 rng(9000u + static_cast<unsigned>(n));
    Eigen::VectorXd a_ab(n + 2);
    const Eigen::VectorXd x = test::random_snake_state(n, rng), u = test::random_joint_torques(n, rng);
    aba.accelerations(x, u, wa, a_ab);
    const Eigen::VectorXd a_ne = newton_euler_accelerations(P, x, u);
    const double e = rel_diff(a_ab, a_ne);
    if (e > worst[n % 2]) worst[n % 2] = e, worst_n[n % 2] = n;
    EXPECT_LT(e, kTol) << cur.name << ", n = " << n;
  }
  for (int k = 0; k < 2; ++k) {
    RecordProperty(std::string("worst_vs_newton_euler_") + kCurrents[k].name,
                   sci(worst[k], 3) + " at n = " + std::to_string(worst_n[k]));
    std::cout << "articulated vs Newton-Euler (" << kCurrents[k].name << "): worst " << sci(worst[k], 3)
              << " at n = " << worst_n[k] << "\n";
  }
}

TEST(SnakeArticulated, FluidPowerEqualsTheClosedFormsByProduct) {
  // The fluid power −Σ f·v − Σ τ θ̇ of the same state, against SnakeModel's (same definition,
  // computed from its own accelerations): 1e-12 relative to max(|P|, 1 W).
  for (const Current& cur : kCurrents) {
    for (int n : {2, 3, 5, 10, 20, 33, 64, 200}) {
      const SnakeParams P = params_for(n, cur.vx, cur.vy);
      const SnakeModel cf(P);
      const SnakeArticulated aba(P);
      SnakeWorkspace ws(n);
      SnakeArticulatedWorkspace wa(n);
      std::mt19937 rng(300u + static_cast<unsigned>(n));
      Eigen::VectorXd a_cf(n + 2), a_ab(n + 2);
      for (int trial = 0; trial < 3; ++trial) {
        const Eigen::VectorXd x = test::random_snake_state(n, rng), u = test::random_joint_torques(n, rng);
        const double p_cf = cf.accelerations_and_fluid_power(x, u, ws, a_cf);
        const double p_ab = aba.accelerations_and_fluid_power(x, u, wa, a_ab);
        EXPECT_GT(std::abs(p_cf), 1e-3) << "a state with fluid power (guard)";
        EXPECT_LT(std::abs(p_ab - p_cf) / std::max(std::abs(p_cf), 1.0), kTol) << cur.name << ", n = " << n;
        Eigen::VectorXd a_only(n + 2);
        aba.accelerations(x, u, wa, a_only);
        EXPECT_EQ(a_only, a_ab) << "the power is a by-product: same accelerations";
      }
    }
  }
}

TEST(SnakeArticulated, ZeroInputAtRestStaysAtRest) {
  // θ̇ = 0, ṗ = 0, u = 0, no current: no force acts, the accelerations are exactly zero (every
  // term of the recursion is a product with a velocity or a torque).
  for (int n : {2, 7, 50}) {
    const SnakeArticulated aba(params_for(n, 0, 0));
    SnakeArticulatedWorkspace wa(n);
    std::mt19937 rng(11u);
    Eigen::VectorXd x = test::random_snake_state(n, rng);
    x.tail(n + 2).setZero();
    Eigen::VectorXd acc(n + 2);
    aba.accelerations(x, Eigen::VectorXd::Zero(n - 1), wa, acc);
    EXPECT_EQ(acc.cwiseAbs().maxCoeff(), 0.0) << "n = " << n;
  }
}

TEST(SnakeArticulated, AJointTorqueOnAStraightSnakeAtRestSpinsBothLinksAboutTheirCms) {
  // Analytic case, n = 2 at rest (no drag), straight along x, torque u on the joint: link 0 gets
  // +u, link 1 gets −u (Dᵀu). Mirror symmetry about the joint gives θ̈_1 = −θ̈_0 and equal CM
  // accelerations along y; momentum (both normal, mass m + µn each) makes them zero. Then the
  // joint force on link 0 is (m + µn)·0 = 0 and (J + λ1) θ̈_0 = u: θ̈_0 = u / (J + λ1), p̈ = 0
  // (the joint itself accelerates, at l θ̈_0 ŷ).
  SnakeParams P = params_for(2, 0, 0);
  const SnakeArticulated aba(P);
  SnakeArticulatedWorkspace wa(2);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
  Eigen::VectorXd acc(4);
  const double u = 0.37;
  aba.accelerations(x, Eigen::VectorXd::Constant(1, u), wa, acc);
  const double expected = u / (P.link_inertia() + P.lambda1);
  EXPECT_NEAR(acc[0], expected, 1e-13 * expected);
  EXPECT_NEAR(acc[1], -expected, 1e-13 * expected);
  EXPECT_NEAR(acc[2], 0.0, 1e-13 * expected);
  EXPECT_NEAR(acc[3], 0.0, 1e-13 * expected);
}

TEST(SnakeArticulated, AStraightTranslatingSnakeFeelsTheAnisotropicMassAndDrag) {
  // Analytic case: a straight snake (every θ = ψ = 0.4 rad), no rotation, CM velocity
  // ṗ = w t̂ + v n̂, no current, u = 0. Every link feels the same drag, nothing couples them, so
  // θ̈ = 0 and each link (hence the CM) accelerates as a free body with mass m along t̂ and
  // m + µn along n̂ (the anisotropic inertia, rotated by ψ):
  //   p̈ = −c_t (w + w|w|)/m t̂ − c_n (v + v|v|)/(m + µn) n̂.   Tolerance 1e-13 relative (rounding).
  const double psi = 0.4, w = 0.3, v = -0.2;
  for (int n : {2, 5, 40}) {
    const SnakeParams P = params_for(n, 0, 0);
    const SnakeArticulated aba(P);
    SnakeArticulatedWorkspace wa(n);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n + 4), acc(n + 2);
    x.head(n).setConstant(psi);
    const Eigen::Vector2d t(std::cos(psi), std::sin(psi)), nh(-std::sin(psi), std::cos(psi));
    x.tail(2) = w * t + v * nh;
    aba.accelerations(x, Eigen::VectorXd::Zero(n - 1), wa, acc);
    const Eigen::Vector2d expected = -P.ct * (w + w * std::abs(w)) / P.link_mass_kg * t -
                                     P.cn * (v + v * std::abs(v)) / (P.link_mass_kg + P.mu_n) * nh;
    const double scale = expected.norm();
    EXPECT_LT(acc.head(n).cwiseAbs().maxCoeff(), 1e-13 * scale) << "n = " << n;
    EXPECT_LT((acc.tail(2) - expected).cwiseAbs().maxCoeff(), 1e-13 * scale) << "n = " << n;
  }
}

}  // namespace
}  // namespace eelab
