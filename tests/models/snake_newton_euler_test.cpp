// The two formulations of the snake robot's dynamics must agree: the closed form of the paper
// (SnakeModel::accelerations, eq. 10-17) and the Newton-Euler balances of every link
// (newton_euler_accelerations, a separate implementation that shares no code with it beyond the
// parameters). model-notes §1: "implementing both and testing one against the other is the
// cheapest strong test there is".

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "models/snake_model.hpp"
#include "models/snake_newton_euler.hpp"
#include "tests/support/random_state.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::sci;

struct Case {
  int n;
  double vx, vy;  // ocean current
};

class ClosedFormVsNewtonEuler : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedFormVsNewtonEuler, AgreeOnRandomStates) {
  // Random θ ∈ [−π, π], θ̇ ∈ [−2, 2] rad/s, ṗ ∈ [−1, 1] m/s, u ∈ [−1, 1] N m, p ∈ [−3, 3] m (fixed
  // seed per case). Both solve the same linear equations in different forms, so they agree to
  // rounding amplified by the conditioning of M_θ; acceptance criterion: 1e-10 relative to the
  // scale of the accelerations, ‖a_cf − a_ne‖∞ ≤ 1e-10 · max(‖a_ne‖∞, 1).
  const Case c = GetParam();
  SnakeParams P;
  P.links = c.n;
  P.current_m_s = {c.vx, c.vy};
  const SnakeModel model(P);
  SnakeWorkspace ws(c.n);
  std::mt19937 rng(1000u + 17u * static_cast<unsigned>(c.n) + (c.vx != 0.0 ? 1u : 0u));
  const int n = c.n;
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x =
        test::random_snake_state(n, rng, {.angle = std::numbers::pi, .position = 3, .rate = 2, .velocity = 1});
    const Eigen::VectorXd u = test::random_joint_torques(n, rng);

    Eigen::VectorXd a_cf(n + 2);
    model.accelerations(x, u, ws, a_cf);
    const Eigen::VectorXd a_ne = newton_euler_accelerations(P, x, u);
    ASSERT_EQ(a_ne.size(), n + 2);
    ASSERT_TRUE(a_cf.allFinite());
    const double scale = std::max(a_ne.cwiseAbs().maxCoeff(), 1.0);
    const double err = (a_cf - a_ne).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-10) << "n = " << n << ", trial " << trial << "\nclosed form " << a_cf.transpose()
                          << "\nNewton-Euler " << a_ne.transpose();
  }
  RecordProperty("worst_relative_difference", sci(worst));
}

INSTANTIATE_TEST_SUITE_P(Snake, ClosedFormVsNewtonEuler,
                         ::testing::Values(Case{2, 0, 0}, Case{3, 0, 0}, Case{5, 0, 0}, Case{10, 0, 0}, Case{20, 0, 0},
                                           Case{2, 0.3, -0.2}, Case{3, 0.3, -0.2}, Case{5, 0.3, -0.2},
                                           Case{10, 0.3, -0.2}, Case{20, 0.3, -0.2}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = std::to_string(info.param.n);
                           name.insert(0, 1, 'n');
                           name += info.param.vx != 0.0 ? "_current" : "_still";
                           return name;
                         });

TEST(ClosedFormVsNewtonEuler, AgreeOnBothSidesOfTheCholeskyBoundary) {
  // M_θ is factorised by the hand-written Cholesky up to SnakeModel::kSmallCholesky links and by
  // Eigen's LLT above: both paths against the Newton-Euler formulation, with and without current,
  // same acceptance criterion as above (1e-10 relative).
  for (int n : {SnakeModel::kSmallCholesky, SnakeModel::kSmallCholesky + 1}) {
    for (const auto& cur : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.2)}) {
      SnakeParams P;
      P.links = n;
      P.current_m_s = {cur.x(), cur.y()};
      const SnakeModel model(P);
      SnakeWorkspace ws(n);
      std::mt19937 rng(500u + static_cast<unsigned>(n));
      std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), rate(-2, 2), vel(-1, 1),
          torque(-1, 1);
      for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd x(2 * n + 4), u(n - 1);
        for (int i = 0; i < n; ++i) x[i] = ang(rng);
        x[n] = x[n + 1] = 0.5;
        for (int i = 0; i < n; ++i) x[n + 2 + i] = rate(rng);
        x[2 * n + 2] = vel(rng);
        x[2 * n + 3] = vel(rng);
        for (int k = 0; k < n - 1; ++k) u[k] = torque(rng);
        Eigen::VectorXd a_cf(n + 2);
        model.accelerations(x, u, ws, a_cf);
        const Eigen::VectorXd a_ne = newton_euler_accelerations(P, x, u);
        const double scale = std::max(a_ne.cwiseAbs().maxCoeff(), 1.0);
        EXPECT_LT((a_cf - a_ne).cwiseAbs().maxCoeff() / scale, 1e-10) << "n = " << n << ", trial " << trial;
      }
    }
  }
}

TEST(NewtonEuler, IsNotTriviallyZero) {
  // Guard for the comparison above: on a moving state the accelerations are O(1) (so agreement is
  // not agreement of two zeros), and the current changes them (so the current terms are tested).
  SnakeParams P;
  P.links = 5;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(14);
  x << 0.3, -0.2, 0.1, 0.4, -0.5, 0, 0, 1.0, -0.5, 0.2, 0.7, -1.0, 0.3, -0.1;
  const Eigen::VectorXd u = (Eigen::VectorXd(4) << 0.5, -0.2, 0.1, 0.3).finished();
  const Eigen::VectorXd a0 = newton_euler_accelerations(P, x, u);
  EXPECT_GT(a0.cwiseAbs().maxCoeff(), 0.1);
  P.current_m_s = {0.3, -0.2};
  const Eigen::VectorXd a1 = newton_euler_accelerations(P, x, u);
  EXPECT_GT((a1 - a0).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace eelab
