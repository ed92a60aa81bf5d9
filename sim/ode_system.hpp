#pragma once
// What an integrator sees of a simulation: a first-order system ẋ = f(t, x) of `state_size`
// states, plus `quadrature_size` integrals q̇ = h(t, x) that do not feed back into f (energy,
// path length). Integrators may treat the quadratures specially (CVODES integrates them
// outside the Newton iteration) but must include them in error control.
// Both callbacks return false when the result is not finite; they must not allocate.

namespace eelab {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int state_size() const = 0;
  virtual int quadrature_size() const = 0;
  virtual bool rhs(double t, const double* x, double* xdot) = 0;
  virtual bool quadrature_rhs(double t, const double* x, double* qdot) = 0;
  // m > 0 declares a second-order structure: x = [q; v] with q and v of size m (state_size = 2m)
  // and the first m components of f exactly v (q̇ = v), so ∂f/∂x = [[0, I], [∂a/∂q, ∂a/∂v]].
  // Integrators may exploit it (radau solves its Newton systems in m unknowns instead of 2m).
  virtual int second_order_size() const { return 0; }
};

}  // namespace eelab
