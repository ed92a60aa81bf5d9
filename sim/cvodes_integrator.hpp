#pragma once
// SUNDIALS CVODES: BDF (Newton iteration with a dense difference-quotient Jacobian) for stiff
// problems, Adams (fixed-point iteration) for non-stiff ones. Quadratures use CVODES's own
// quadrature module, which keeps them out of the Newton system but under error control.

#include "sim/integrator.hpp"

namespace eelab {

std::unique_ptr<Integrator> make_cvodes_integrator(OdeSystem& system, const SolverSettings& settings);

}  // namespace eelab
