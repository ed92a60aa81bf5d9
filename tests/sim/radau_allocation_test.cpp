// sim/radau_integrator allocates nothing after construction (its header's claim; the hot loop of
// a snake run with method radau): reset(), step() (Newton iterations, Jacobians, LU factors, the
// error test, rejected steps) and interpolate() are counted over a whole snake run, for both of
// its linear-algebra paths (with and without the second-order structure).
// The counters are those of tests/support/counting_allocator.hpp (operator new and malloc, so
// Eigen temporaries are seen; rhs_allocation_test.cpp checks that they are).

#include <gtest/gtest.h>

#include <vector>

#include "sim/radau_integrator.hpp"
#include "sim/snake_system.hpp"

#include "tests/support/counting_allocator.hpp"  // counted(): the allocation functions of this executable

namespace eelab {
namespace {

// The snake system with its second-order structure hidden: radau then factorises 2m×2m matrices.
class Unstructured final : public OdeSystem {
 public:
  explicit Unstructured(OdeSystem& s) : s_(s) {}
  int state_size() const override { return s_.state_size(); }
  int quadrature_size() const override { return s_.quadrature_size(); }
  bool rhs(double t, const double* x, double* xdot) override { return s_.rhs(t, x, xdot); }
  bool quadrature_rhs(double t, const double* x, double* q) override { return s_.quadrature_rhs(t, x, q); }

 private:
  OdeSystem& s_;
};

TEST(RadauAllocation, ASnakeRunAllocatesNothing) {
  for (const int n : {5, 10}) {
    for (const bool structured : {true, false}) {
      SnakeSpec spec;
      spec.params.links = n;
      SnakeSystem snake(spec);
      Unstructured plain(snake);
      OdeSystem& sys = structured ? static_cast<OdeSystem&>(snake) : plain;
      SolverSettings s;
      s.method = SolverMethod::radau;
      auto integ = make_radau_integrator(sys, s);
      std::vector<double> x0(sys.state_size()), q0(sys.quadrature_size(), 0.0);
      snake.initial_state(x0.data());
      std::vector<double> x(x0.size()), q(q0.size());
      bool ok = true;
      const Counts c = counted([&] {
        integ->reset(0.0, x0.data(), q0.data());
        while (ok && integ->t() < 8.0) {
          ok = integ->step(8.0);
          integ->interpolate(0.5 * (integ->t_prev() + integ->t()), x.data(), q.data());
        }
      });
      ASSERT_TRUE(ok) << integ->error();
      const SolverStats st = integ->stats();
      EXPECT_GT(st.jacobian_evals, 1);  // the counted code includes Jacobians and factorisations
      EXPECT_GT(st.failed_steps, 0);    // and rejected steps (the retry with its second filter pass)
      EXPECT_EQ(c.allocations(), 0) << "n = " << n << ", structured " << structured << " (operator new " << c.news
                                    << ", malloc " << c.mallocs << ")";
    }
  }
}

}  // namespace
}  // namespace eelab
