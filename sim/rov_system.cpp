#include "sim/rov_system.hpp"

#include <algorithm>
#include <cmath>

namespace eelab {

RovSystem::RovSystem(const RovSpec& spec)
    : model_(spec.params), tau_(spec.tau), x0_(RovModel::state_from_pose(spec.pose_si(), spec.velocity_si())) {}

bool RovSystem::rhs(double, const double* x, double* xdot) {
  const Eigen::Map<const Vector13d> xs(x);
  Eigen::Map<Vector13d> dx(xdot);
  model_.derivative(xs, tau_, dx);
  return dx.allFinite();
}

bool RovSystem::quadrature_rhs(double, const double* x, double* qdot) {
  const Eigen::Map<const Vector6d> nu(x + 7);
  double p = 0.0;
  for (int i = 0; i < 6; ++i) {
    qdot[kBreakdown + i] = tau_[i] * nu[i];
    p += qdot[kBreakdown + i];
  }
  qdot[kEnergy] = p;
  qdot[kEnergyAbs] = std::abs(p);
  qdot[kEnergyPos] = std::max(p, 0.0);
  qdot[kFluid] = nu.dot(model_.params().D * nu);
  qdot[kPath] = nu.head<3>().norm();  // |R ν₁| = |ν₁|
  for (int i = 0; i < quadrature_size(); ++i)
    if (!std::isfinite(qdot[i])) return false;
  return true;
}

void RovSystem::initial_state(double* x) const { std::copy(x0_.data(), x0_.data() + 13, x); }

Eigen::Vector3d RovSystem::position(const double* x) const { return {x[0], x[1], x[2]}; }

Eigen::Vector3d RovSystem::attitude(const double* x) const {
  return euler_from_quaternion(Eigen::Map<const Eigen::Vector4d>(x + 3));
}

double RovSystem::speed(const double* x) const { return Eigen::Map<const Eigen::Vector3d>(x + 7).norm(); }

double RovSystem::power(double, const double* x) { return tau_.dot(Eigen::Map<const Vector6d>(x + 7)); }

EnergyAudit RovSystem::audit(const double* x0, const double* x1, const double* q1) {
  const Eigen::Map<const Vector13d> a(x0), b(x1);
  EnergyAudit r;
  r.actuator_work_j = q1[kEnergy];
  const Vector6d nu0 = a.segment<6>(7), nu1 = b.segment<6>(7);
  const double ke_change = model_.kinetic_energy(nu1) - model_.kinetic_energy(nu0);  // M incl. added mass
  r.kinetic_rigid_change_j = model_.kinetic_energy_rigid(nu1) - model_.kinetic_energy_rigid(nu0);
  r.kinetic_added_change_j = ke_change - r.kinetic_rigid_change_j;
  r.potential_change_j = model_.potential_energy(b) - model_.potential_energy(a);
  r.dissipated_j = q1[kFluid];
  const double balance = ke_change + r.potential_change_j + r.dissipated_j;
  // Relative to the larger of ∫|P| dt and the energy moved between the terms, so that a run
  // without actuation (τ = 0: the balance is between ΔKE, ΔU and dissipation) is judged too.
  r.residual = std::abs(r.actuator_work_j - balance) /
               std::max({q1[kEnergyAbs],
                         std::abs(ke_change) + std::abs(r.potential_change_j) + std::abs(r.dissipated_j), 1e-300});
  return r;
}

}  // namespace eelab
