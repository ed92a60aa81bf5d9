#include "sim/odeint_integrator.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <exception>

namespace eelab {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Dopri = odeint::runge_kutta_dopri5<State>;
using DenseStepper = odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<Dopri>>;

class OdeintIntegrator final : public Integrator {
 public:
  OdeintIntegrator(OdeSystem& system, const SolverSettings& settings)
      : sys_(system), settings_(settings), n_(system.state_size()), nq_(system.quadrature_size()), x_(n_ + nq_),
        tmp_(n_ + nq_),
        stepper_(settings.max_step_s > 0
                     ? odeint::make_dense_output(settings.atol, settings.rtol, settings.max_step_s, Dopri())
                     : odeint::make_dense_output(settings.atol, settings.rtol, Dopri())) {}

  void reset(double t0, const double* x0, const double* q0) override {
    std::copy(x0, x0 + n_, x_.begin());
    std::copy(q0, q0 + nq_, x_.begin() + n_);
    t_ = t_prev_ = t0;
    // A small first step; the controller grows it.
    stepper_.initialize(x_, t0, 1e-4);
    stats_ = {};
    error_.clear();
  }

  bool step(double t_stop) override {
    if (t_stop <= t_) return false;
    if (stats_.steps >= settings_.max_steps) {
      error_ = "rk45: maximum number of steps reached";
      return false;
    }
    try {
      auto system = [this](const State& x, State& dx, double t) {
        ++stats_.rhs_evals;
        if (!sys_.rhs(t, x.data(), dx.data()) || !sys_.quadrature_rhs(t, x.data(), dx.data() + n_))
          dx.assign(dx.size(), std::nan(""));
      };
      const auto [t0, t1] = stepper_.do_step(system);
      t_prev_ = t0;
      t_ = t1;
      ++stats_.steps;
    } catch (const std::exception& e) {
      error_ = std::string("rk45 failed: ") + e.what();
      return false;
    }
    return true;
  }

  double t() const override { return t_; }
  double t_prev() const override { return t_prev_; }

  void interpolate(double t, double* x, double* q) override {
    t = std::clamp(t, t_prev_, t_);
    // Before the first step since reset() the stepper has no interpolant yet (its old-state
    // buffers are empty, or stale from a previous run): the only admissible t is t0, whose
    // state is the initial one still held in x_. (Calling calc_state here crashed.)
    if (stats_.steps == 0) {
      std::copy(x_.begin(), x_.begin() + n_, x);
      if (q) std::copy(x_.begin() + n_, x_.end(), q);
      return;
    }
    stepper_.calc_state(t, tmp_);
    std::copy(tmp_.begin(), tmp_.begin() + n_, x);
    if (q) std::copy(tmp_.begin() + n_, tmp_.end(), q);
  }

  SolverStats stats() const override { return stats_; }
  const std::string& error() const override { return error_; }

 private:
  OdeSystem& sys_;
  SolverSettings settings_;
  int n_, nq_;
  State x_, tmp_;
  DenseStepper stepper_;
  double t_ = 0.0, t_prev_ = 0.0;
  SolverStats stats_;
  std::string error_;
};

}  // namespace

std::unique_ptr<Integrator> make_odeint_integrator(OdeSystem& system, const SolverSettings& settings) {
  return std::make_unique<OdeintIntegrator>(system, settings);
}

}  // namespace eelab
