// The right-hand sides must not allocate (ode_system.hpp): rhs() and quadrature_rhs() of
// SnakeSystem and RovSystem are called millions of times per run.
//
// This executable replaces the global allocation functions with counting versions:
//   * operator new / new[] / delete / delete[] (all the usual variants), and
//   * malloc / calloc / realloc / free (glibc: forwarded to __libc_malloc & co).
// The second is needed because Eigen allocates its dynamic-size temporaries with std::malloc, not
// with operator new: a counter on operator new alone would never see an Eigen temporary (a test
// that could not fail). Counting is switched on only around the calls under test.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <vector>

#include "sim/rov_system.hpp"
#include "sim/snake_system.hpp"

#include "tests/support/counting_allocator.hpp"  // counted(): the allocation functions of this executable

namespace eelab {
namespace {

void* volatile g_sink = nullptr;  // keeps the sanity allocations observable

TEST(RhsAllocation, TheCountersSeeOperatorNewAndEigenTemporaries) {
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
  EXPECT_GE(c2.frees, 1);
  // and a dynamic-size Eigen product into a temporary (no noalias, non-direct operand) allocates
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(30, 30);
  Eigen::VectorXd b = Eigen::VectorXd::Random(30), y(30);
  const Counts c3 = counted([&] {
    y = A * (b.array().sin()).matrix();
    g_sink = y.data();
  });
  EXPECT_GE(c3.allocations(), 1);
}

// A state off the gait's initial state (so that no term vanishes) and a second, different one.
std::vector<double> perturbed_state(const SnakeSystem& sys, double shift) {
  std::vector<double> x(sys.state_size());
  sys.initial_state(x.data());
  for (size_t i = 0; i < x.size(); ++i) x[i] += shift * std::sin(1.0 + 0.7 * i);
  return x;
}

class SnakeRhsAllocation : public ::testing::TestWithParam<int> {};

TEST_P(SnakeRhsAllocation, RhsAndQuadraturesDoNotAllocate) {
  // n = 5, 10, 20, with and without ocean current (the current has its own code path): the
  // sequence rhs(t, x), quadrature_rhs(t, x) (reuses the accelerations), quadrature_rhs(t', x')
  // (computes them itself), repeated at several times, allocates nothing (acceptance criterion).
  const int n = GetParam();
  for (const auto& cur : {std::array<double, 2>{0, 0}, std::array<double, 2>{0.2, -0.1}}) {
    SnakeSpec spec;
    spec.params.links = n;
    spec.params.current_m_s = cur;
    SnakeSystem sys(spec);
    const std::vector<double> x1 = perturbed_state(sys, 0.05), x2 = perturbed_state(sys, -0.08);
    std::vector<double> xdot(sys.state_size()), q(sys.quadrature_size());
    bool ok = true;
    const Counts c = counted([&] {
      for (int k = 0; k < 5; ++k) {
        const double t = 0.1 * k;
        ok = sys.rhs(t, x1.data(), xdot.data()) && ok;
        ok = sys.quadrature_rhs(t, x1.data(), q.data()) && ok;
        ok = sys.quadrature_rhs(t + 0.05, x2.data(), q.data()) && ok;
        ok = sys.rhs(t + 0.05, x2.data(), xdot.data()) && ok;
      }
    });
    EXPECT_TRUE(ok);
    EXPECT_EQ(c.allocations(), 0) << "n = " << n << " (operator new " << c.news << ", malloc " << c.mallocs << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Sim, SnakeRhsAllocation, ::testing::Values(5, 10, 20));

TEST(RhsAllocation, RovRhsAndQuadraturesDoNotAllocate) {
  // All ROV quantities are fixed-size (6, 13): nothing may allocate. Both Coriolis models.
  for (auto cm : {CoriolisModel::full, CoriolisModel::rigid_body}) {
    RovSpec spec;
    spec.params.coriolis = cm;
    RovSystem sys(spec);
    std::vector<double> x(13), xdot(13), q(sys.quadrature_size());
    sys.initial_state(x.data());
    x[4] = 0.3;  // some attitude (unnormalised quaternion is normalised inside)
    x[10] = 0.2;
    bool ok = true;
    const Counts c = counted([&] {
      for (int k = 0; k < 5; ++k) {
        ok = sys.rhs(0.1 * k, x.data(), xdot.data()) && ok;
        ok = sys.quadrature_rhs(0.1 * k, x.data(), q.data()) && ok;
      }
    });
    EXPECT_TRUE(ok);
    EXPECT_EQ(c.allocations(), 0) << "operator new " << c.news << ", malloc " << c.mallocs;
  }
}

TEST(RhsAllocation, LargeSnakeAllocationsAreTransient) {
  // n = 200 (the largest allowed): above SnakeModel::kSmallCholesky links M_θ is factorised by
  // Eigen's blocked LLT, whose inner products may pack operands in heap buffers beyond
  // EIGEN_STACK_ALLOCATION_LIMIT (the two 200×200 GEMMs K·diag·Kᵀ the closed form used before made
  // 4 heap allocations per rhs(); since the O(n²) rewrite 0 are observed). The count is reported,
  // not asserted. What is asserted:
  // every allocation is released within the same calls (no leak, no growth with the number of
  // calls), so the cost is per call and bounded.
  SnakeSpec spec;
  spec.params.links = 200;
  SnakeSystem sys(spec);
  const std::vector<double> x = perturbed_state(sys, 0.01);
  std::vector<double> xdot(sys.state_size()), q(sys.quadrature_size());
  const Counts c1 = counted([&] {
    sys.rhs(0.0, x.data(), xdot.data());
    sys.quadrature_rhs(0.0, x.data(), q.data());
  });
  const Counts c5 = counted([&] {
    for (int k = 0; k < 5; ++k) {
      sys.rhs(0.1 * k, x.data(), xdot.data());
      sys.quadrature_rhs(0.1 * k, x.data(), q.data());
    }
  });
  EXPECT_EQ(c1.allocations(), c1.frees);
  EXPECT_EQ(c5.allocations(), c5.frees);
  EXPECT_EQ(c5.allocations(), 5 * c1.allocations());
  std::cout << "n = 200: " << c1.allocations() << " heap allocations per rhs() + quadrature_rhs() pair\n";
  RecordProperty("allocations_per_call_n200", static_cast<int>(c1.allocations()));
}

}  // namespace
}  // namespace eelab
