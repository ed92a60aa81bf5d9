// Tests of the choice of formulation in sim/snake_system: below SnakeArticulated::kFasterFromLinks
// links the right-hand side is the closed form's, bit for bit (runs with few links are unchanged);
// from there on it is the articulated-body recursion's, which equals the closed form to 1e-12
// relative (the acceptance criterion of tests/models/snake_articulated_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "models/snake_articulated.hpp"
#include "models/snake_model.hpp"
#include "sim/snake_system.hpp"

namespace eelab {
namespace {

// The gait's initial state with every component shifted (so that no term vanishes).
std::vector<double> shifted_state(const SnakeSystem& sys, double shift) {
  std::vector<double> x(sys.state_size());
  sys.initial_state(x.data());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += shift * std::sin(1.0 + 0.7 * static_cast<double>(i));
  return x;
}

TEST(SnakeSystemFormulation, TheArticulatedRecursionIsUsedFromTheCrossoverOn) {
  constexpr int k = SnakeArticulated::kFasterFromLinks;
  static_assert(k >= 2 && k <= 200, "the crossover lies inside the allowed link counts");
  for (int n : {2, k - 1, k, 200}) {
    if (n < 2) continue;
    SnakeSpec spec;
    spec.params.links = n;
    EXPECT_EQ(SnakeSystem(spec).uses_articulated(), n >= k) << "n = " << n;
  }
}

TEST(SnakeSystemFormulation, RhsAndFluidPowerEqualTheFormulationInUse) {
  // For n on both sides of the crossover, with and without current: rhs() and the fluid-power
  // quadrature are exactly (EXPECT_EQ) those of the formulation in use, and within 1e-12 relative
  // of the closed form (for n below the crossover that is the same thing, bit for bit).
  constexpr int k = SnakeArticulated::kFasterFromLinks;
  for (int n : {3, k - 1, k, k + 1, 64, 200}) {
    if (n < 2) continue;
    for (const auto& cur : {std::array<double, 2>{0, 0}, std::array<double, 2>{0.2, -0.1}}) {
      SnakeSpec spec;
      spec.params.links = n;
      spec.params.current_m_s = cur;
      SnakeSystem sys(spec);
      const SnakeModel closed(spec.params);
      const SnakeArticulated articulated(spec.params);
      SnakeWorkspace ws(n);
      SnakeArticulatedWorkspace wa(n);
      const std::vector<double> x = shifted_state(sys, 0.07);
      const Eigen::Map<const Eigen::VectorXd> xs(x.data(), sys.state_size());
      std::vector<double> xdot(sys.state_size()), q(sys.quadrature_size());
      const double t = 0.41;
      ASSERT_TRUE(sys.rhs(t, x.data(), xdot.data()));
      const Eigen::VectorXd u = sys.control(t, x.data());
      Eigen::VectorXd a_cf(n + 2), a_ab(n + 2);
      const double p_cf = closed.accelerations_and_fluid_power(xs, u, ws, a_cf);
      const double p_ab = articulated.accelerations_and_fluid_power(xs, u, wa, a_ab);
      const Eigen::VectorXd& a_used = n >= k ? a_ab : a_cf;
      const double scale = std::max(1.0, a_cf.cwiseAbs().maxCoeff());
      for (int i = 0; i < n + 2; ++i) {
        EXPECT_EQ(xdot[n + 2 + i], a_used[i]) << "n = " << n << ", i = " << i;
        EXPECT_NEAR(xdot[n + 2 + i], a_cf[i], 1e-12 * scale) << "n = " << n << ", i = " << i;
      }
      // A quadrature at a new time computes the fluid power itself (no cache hit).
      ASSERT_TRUE(sys.quadrature_rhs(t + 0.01, x.data(), q.data()));
      std::vector<double> q_same(sys.quadrature_size());
      ASSERT_TRUE(sys.rhs(t, x.data(), xdot.data()));
      ASSERT_TRUE(sys.quadrature_rhs(t, x.data(), q_same.data()));  // cache hit: the rhs' value
      EXPECT_EQ(q_same[kFluid], n >= k ? p_ab : p_cf) << "n = " << n;
      EXPECT_NEAR(q_same[kFluid], p_cf, 1e-12 * std::max(1.0, std::abs(p_cf))) << "n = " << n;
    }
  }
}

}  // namespace
}  // namespace eelab
