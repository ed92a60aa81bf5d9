#pragma once
// A one-step-at-a-time integrator with dense output. The driver calls step() and then reads
// states anywhere in [t_prev(), t()] through interpolate(); events and output samples are
// located on that interpolant, never on the step grid. Integrators know nothing of physics.

#include <memory>
#include <string>
#include <vector>

#include "sim/ode_system.hpp"

namespace eelab {

enum class SolverMethod { bdf, adams, rk45, radau };

struct SolverSettings {
  SolverMethod method = SolverMethod::radau;  // the fastest and most accurate for the snake (docs/benchmarks.md)
  double rtol = 1e-8;
  double atol = 1e-8;
  double max_step_s = 0.0;  // 0: no limit
  long max_steps = 20'000'000;
};

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;  // includes evaluations for finite-difference Jacobians
  long jacobian_evals = 0;
  long failed_steps = 0;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Start at t0 from x0 (size state_size) and q0 (size quadrature_size).
  virtual void reset(double t0, const double* x0, const double* q0) = 0;
  // One internal step. CVODES (bdf, adams) never steps past t_stop and ends exactly on it; rk45
  // (odeint's dense-output stepper) ignores t_stop, so its last step may end past t_stop — the
  // interpolant then covers t_stop, and callers must not use states beyond it.
  // Returns false on failure (see error()).
  virtual bool step(double t_stop) = 0;
  virtual double t() const = 0;
  virtual double t_prev() const = 0;
  // State and quadratures at t in [t_prev(), t()]; q may be null (the state only).
  virtual void interpolate(double t, double* x, double* q) = 0;
  virtual SolverStats stats() const = 0;
  virtual const std::string& error() const = 0;
};

std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const SolverSettings& settings);
const char* to_string(SolverMethod method);

}  // namespace eelab
