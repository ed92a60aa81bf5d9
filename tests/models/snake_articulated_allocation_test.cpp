// The articulated-body recursion must not allocate once its workspace exists (it is the snake's
// right-hand side from SnakeArticulated::kFasterFromLinks links on, called millions of times per
// run). Counting allocation functions replace the global ones in this executable
// (counting_allocator.hpp), so they see operator new and Eigen's std::malloc temporaries alike.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/counting_allocator.hpp"
#include "models/snake_articulated.hpp"
#include "tests/support/random_state.hpp"

namespace eelab {
namespace {

void* volatile g_sink = nullptr;

TEST(ArticulatedAllocation, TheCountersSeeOperatorNewAndEigenTemporaries) {
  // Guard against a test that cannot fail: both allocation routes are counted.
  const Counts c1 = counted([] {
    int* p = new int[16];
    g_sink = p;
    delete[] static_cast<int*>(g_sink);
  });
  EXPECT_GE(c1.news, 1);
  const Counts c2 = counted([] {
    Eigen::VectorXd v = Eigen::VectorXd::Constant(100, 1.0);  // Eigen: std::malloc
    g_sink = v.data();
  });
  EXPECT_GE(c2.mallocs, 1);
}

TEST(ArticulatedAllocation, AccelerationsAndFluidPowerDoNotAllocate) {
  // n = 2, 12, 50, 200, with and without current: both entry points, on two different states
  // each, several times, allocate nothing (acceptance criterion: exactly 0).
  for (int n : {2, 12, 50, 200}) {
    for (double cur : {0.0, 0.2}) {
      SnakeParams P;
      P.links = n;
      P.current_m_s = {cur, -cur};
      const SnakeArticulated aba(P);
      SnakeArticulatedWorkspace ws(n);
      std::mt19937 rng(42u + static_cast<unsigned>(n));
      const Eigen::VectorXd x1 = test::random_snake_state(n, rng), x2 = test::random_snake_state(n, rng);
      const Eigen::VectorXd u = test::random_joint_torques(n, rng);
      Eigen::VectorXd acc(n + 2);
      double power = 0.0;
      const Counts c = counted([&] {
        for (int k = 0; k < 5; ++k) {
          aba.accelerations(x1, u, ws, acc);
          power += aba.accelerations_and_fluid_power(x2, u, ws, acc);
          aba.accelerations(x2, u, ws, acc.segment(0, n + 2));  // through a Ref to a segment
        }
      });
      EXPECT_TRUE(acc.allFinite());
      EXPECT_TRUE(std::isfinite(power));
      EXPECT_EQ(c.allocations(), 0) << "n = " << n << " (operator new " << c.news << ", malloc " << c.mallocs << ")";
    }
  }
}

}  // namespace
}  // namespace eelab
