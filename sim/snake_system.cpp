#include "sim/snake_system.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace eelab {

SnakeSystem::SnakeSystem(const SnakeSpec& spec)
    : model_(spec.params), gait_(spec.gait.to_params(), spec.params.links), kp_(spec.kp), kd_(spec.kd),
      ws_(spec.params.links), articulated_(spec.params), aws_(spec.params.links),
      use_articulated_(spec.params.links >= SnakeArticulated::kFasterFromLinks) {
  const int j = spec.params.links - 1;
  ref_.resize(j, 3 * kRefTimes);
  forget_references();
  phi_.resize(j);
  phid_.resize(j);
  u_.resize(j);
  acc_.resize(spec.params.links + 2);
  xcache_.resize(model_.state_size());
}

const Eigen::VectorXd& SnakeSystem::control(double t, const double* x) {
  const Eigen::Map<const Eigen::VectorXd> xs(x, model_.state_size());
  int k = 0;
  while (k < kRefTimes && ref_t_[k] != t) ++k;
  if (k == kRefTimes) {
    k = ref_next_;
    ref_next_ = (ref_next_ + 1) % kRefTimes;
    gait_.reference(t, ref_.col(3 * k), ref_.col(3 * k + 1), ref_.col(3 * k + 2));
    ref_t_[k] = t;
  }
  model_.joints(xs, phi_, phid_);
  u_ = ref_.col(3 * k + 2) + kp_ * (ref_.col(3 * k) - phi_) + kd_ * (ref_.col(3 * k + 1) - phid_);
  return u_;
}

void SnakeSystem::forget_references() {
  std::fill(std::begin(ref_t_), std::end(ref_t_), std::numeric_limits<double>::quiet_NaN());
  ref_next_ = 0;
}

double SnakeSystem::accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                  Eigen::Ref<Eigen::VectorXd> acc) {
  return use_articulated_ ? articulated_.accelerations_and_fluid_power(x, u_, aws_, acc)
                          : model_.accelerations_and_fluid_power(x, u_, ws_, acc);
}

bool SnakeSystem::rhs(double t, const double* x, double* xdot) {
  const int ns = model_.state_size(), n = model_.links();
  const Eigen::Map<const Eigen::VectorXd> xs(x, ns);
  Eigen::Map<Eigen::VectorXd> dx(xdot, ns);
  control(t, x);
  dx.head(n + 2) = xs.segment(n + 2, n + 2);
  // Keep the fluid power (one O(n) loop more) for a quadrature at the same (t, x).
  fluid_cache_ = accelerations_and_fluid_power(xs, dx.segment(n + 2, n + 2));
  xcache_ = xs;
  tcache_ = t;
  cache_valid_ = true;
  return dx.allFinite();
}

bool SnakeSystem::quadrature_rhs(double t, const double* x, double* qdot) {
  const int ns = model_.state_size(), n = model_.links();
  const Eigen::Map<const Eigen::VectorXd> xs(x, ns);
  control(t, x);
  if (!(cache_valid_ && t == tcache_ && xs == xcache_)) {
    fluid_cache_ = accelerations_and_fluid_power(xs, acc_);
    // fluid_cache_ now belongs to (t, x): update the key too (without this, a later call at the
    // previous rhs() point reused the value of another state).
    xcache_ = xs;
    tcache_ = t;
    cache_valid_ = true;
  }
  double p = 0.0;
  for (int i = 0; i < n - 1; ++i) {
    const double pi = u_[i] * phid_[i];
    qdot[kBreakdown + i] = pi;
    p += pi;
  }
  qdot[kEnergy] = p;
  qdot[kEnergyAbs] = std::abs(p);
  qdot[kEnergyPos] = std::max(p, 0.0);
  qdot[kFluid] = fluid_cache_;
  qdot[kPath] = std::hypot(x[2 * n + 2], x[2 * n + 3]);
  for (int i = 0; i < quadrature_size(); ++i)
    if (!std::isfinite(qdot[i])) return false;
  return true;
}

void SnakeSystem::initial_state(double* x) const {
  // φ(0) = φ*(0), φ̇(0) = φ̇*(0), heading 0 and at rest, CM at the origin (model-notes §1).
  const int j = model_.links() - 1;
  Eigen::VectorXd phi(j), phid(j), phidd(j);
  gait_.reference(0.0, phi, phid, phidd);
  const Eigen::VectorXd x0 =
      model_.state_from_joints(phi, phid, 0.0, 0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  std::copy(x0.data(), x0.data() + x0.size(), x);
}

Eigen::Vector3d SnakeSystem::position(const double* x) const {
  const int n = model_.links();
  return {x[n], x[n + 1], 0.0};
}

Eigen::Vector3d SnakeSystem::attitude(const double* x) const {
  const Eigen::Map<const Eigen::VectorXd> xs(x, model_.state_size());
  return {0.0, 0.0, model_.heading(xs)};
}

double SnakeSystem::speed(const double* x) const {
  const int n = model_.links();
  return std::hypot(x[2 * n + 2], x[2 * n + 3]);
}

double SnakeSystem::forward_speed(const double* x) const {
  const Eigen::Map<const Eigen::VectorXd> xs(x, model_.state_size());
  return model_.forward_velocity(xs);
}

void SnakeSystem::link_poses(const double* x, Eigen::VectorXd& X, Eigen::VectorXd& Y, Eigen::VectorXd& theta) const {
  const int n = model_.links();
  const Eigen::Map<const Eigen::VectorXd> xs(x, model_.state_size());
  X.resize(n);
  Y.resize(n);
  model_.link_positions(xs, X, Y);
  theta = xs.head(n);
}

Eigen::VectorXd SnakeSystem::joint_angles(const double* x) const {
  const int j = model_.links() - 1;
  const Eigen::Map<const Eigen::VectorXd> xs(x, model_.state_size());
  Eigen::VectorXd phi(j), phid(j);
  model_.joints(xs, phi, phid);
  return phi;
}

double SnakeSystem::power(double t, const double* x) {
  control(t, x);
  return u_.dot(phid_);
}

EnergyAudit SnakeSystem::audit(const double* x0, const double* x1, const double* q1) {
  const Eigen::Map<const Eigen::VectorXd> a(x0, model_.state_size()), b(x1, model_.state_size());
  EnergyAudit r;
  r.actuator_work_j = q1[kEnergy];
  r.kinetic_rigid_change_j = model_.kinetic_energy_rigid(b, ws_) - model_.kinetic_energy_rigid(a, ws_);
  r.kinetic_added_change_j = model_.kinetic_energy_added(b, ws_) - model_.kinetic_energy_added(a, ws_);
  r.potential_change_j = 0.0;
  // Power to the fluid = d/dt KE_added + dissipation.
  r.dissipated_j = q1[kFluid] - r.kinetic_added_change_j;
  const double balance = r.kinetic_rigid_change_j + r.kinetic_added_change_j + r.dissipated_j;
  // Relative to the larger of ∫|P| dt and the energy moved between the terms, so that a run
  // without actuation (τ = 0: the balance is between ΔKE, ΔU and dissipation) is judged too.
  r.residual =
      std::abs(r.actuator_work_j - balance) /
      std::max({q1[kEnergyAbs],
                std::abs(r.kinetic_rigid_change_j) + std::abs(r.kinetic_added_change_j) + std::abs(r.dissipated_j),
                1e-300});
  return r;
}

void SnakeSystem::apply(double t, const InputEvent& event) {
  if (event.gait) {
    gait_.change(t, event.gait->to_params(), event.blend_s);
    forget_references();
  }
}

}  // namespace eelab
