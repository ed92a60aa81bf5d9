#pragma once
// Boost.Odeint's Dormand-Prince 5(4) with its dense output (explicit, adaptive). States and
// quadratures are integrated as one vector, so both are under the same error control.

#include "sim/integrator.hpp"

namespace eelab {

std::unique_ptr<Integrator> make_odeint_integrator(OdeSystem& system, const SolverSettings& settings);

}  // namespace eelab
