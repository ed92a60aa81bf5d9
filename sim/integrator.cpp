#include "sim/integrator.hpp"

#include "sim/cvodes_integrator.hpp"
#include "sim/odeint_integrator.hpp"
#include "sim/radau_integrator.hpp"

namespace eelab {

std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const SolverSettings& settings) {
  switch (settings.method) {
    case SolverMethod::bdf:
    case SolverMethod::adams: return make_cvodes_integrator(system, settings);
    case SolverMethod::rk45: return make_odeint_integrator(system, settings);
    case SolverMethod::radau: return make_radau_integrator(system, settings);
  }
  return nullptr;
}

const char* to_string(SolverMethod method) {
  switch (method) {
    case SolverMethod::bdf: return "bdf";
    case SolverMethod::adams: return "adams";
    case SolverMethod::rk45: return "rk45";
    case SolverMethod::radau: return "radau";
  }
  return "?";
}

}  // namespace eelab
