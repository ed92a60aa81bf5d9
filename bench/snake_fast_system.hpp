#pragma once
// EXPERIMENTAL (bench/ only): a RobotSystem that is SnakeSystem with its two hot callbacks
// replaced, to measure in a full run what the suggestions of docs/benchmarks.md buy:
//   rhs            gait reference by angle addition (one sincos per call instead of one per
//                  joint) + PD control + FastSnake accelerations;
//   quadrature_rhs the same control, and FastSnake::accelerations with the fluid power as a
//                  by-product (SnakeSystem recomputes the accelerations, then fluid_power
//                  recomputes velocities and drag); at the (t, x) of the last rhs the fluid
//                  power computed there is reused (as SnakeSystem reuses its accelerations).
// Everything else (initial state, outputs, audit) is forwarded to a real SnakeSystem, so the
// run driver, integrators and results are the production ones.

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/snake_fast.hpp"
#include "models/gait.hpp"
#include "sim/robot_system.hpp"
#include "sim/run_spec.hpp"
#include "sim/snake_system.hpp"

namespace eelab::bench {

template <int N = Eigen::Dynamic>
class FastSnakeSystem final : public RobotSystem {
 public:
  explicit FastSnakeSystem(const SnakeSpec& spec, FastOptions opt = {})
      : ref_(spec), fast_(spec.params, opt), n_(spec.params.links), kp_(spec.kp), kd_(spec.kd) {
    const GaitParams g = spec.gait.to_params();
    const Eigen::VectorXd prof = gait_profile(g, n_);
    const int j = n_ - 1;
    amp_.resize(j);
    sphase_.resize(j);
    cphase_.resize(j);
    for (int k = 0; k < j; ++k) {
      amp_[k] = g.alpha_rad * prof[k];
      sphase_[k] = std::sin(k * g.delta_rad);
      cphase_[k] = std::cos(k * g.delta_rad);
    }
    omega_ = g.omega_rad_s;
    gamma_ = g.gamma_rad;
    u_.resize(j);
    phid_.resize(j);
    acc_.resize(n_ + 2);
    xcache_.resize(2 * n_ + 4);
  }

  int state_size() const override { return ref_.state_size(); }
  int quadrature_size() const override { return ref_.quadrature_size(); }

  bool rhs(double t, const double* x, double* xdot) override {
    const int n = n_;
    control(t, x);
    std::copy(x + n + 2, x + 2 * n + 4, xdot);
    // The fluid power costs one extra O(n) loop here; keep it for a quadrature at the same
    // (t, x) (rk45 evaluates both at every stage; CVODES evaluates the quadrature elsewhere).
    fast_.accelerations(x, u_.data(), xdot + n + 2, &fluid_cache_);
    std::copy(x, x + 2 * n + 4, xcache_.begin());
    tcache_ = t;
    cache_valid_ = true;
    for (int i = 0; i < 2 * n + 4; ++i)
      if (!std::isfinite(xdot[i])) return false;
    return true;
  }

  bool quadrature_rhs(double t, const double* x, double* qdot) override {
    const int n = n_;
    control(t, x);
    double fluid = 0.0;
    if (cache_valid_ && t == tcache_ && std::equal(x, x + 2 * n + 4, xcache_.begin()))
      fluid = fluid_cache_;
    else
      fast_.accelerations(x, u_.data(), acc_.data(), &fluid);
    double p = 0.0;
    for (int i = 0; i < n - 1; ++i) {
      const double pi = u_[i] * phid_[i];
      qdot[kBreakdown + i] = pi;
      p += pi;
    }
    qdot[kEnergy] = p;
    qdot[kEnergyAbs] = std::abs(p);
    qdot[kEnergyPos] = std::max(p, 0.0);
    qdot[kFluid] = fluid;
    qdot[kPath] = std::hypot(x[2 * n + 2], x[2 * n + 3]);
    for (int i = 0; i < quadrature_size(); ++i)
      if (!std::isfinite(qdot[i])) return false;
    return true;
  }

  // u = φ̈* + kp (φ* − φ) + kd (φ̇* − φ̇) with sin(ωt + kδ) = sin ωt cos kδ + cos ωt sin kδ.
  const std::vector<double>& control(double t, const double* x) {
    if (use_ref_control_) {
      const Eigen::VectorXd& u = ref_.control(t, x);
      for (int k = 0; k < n_ - 1; ++k) {
        u_[k] = u[k];
        phid_[k] = x[n_ + 2 + k] - x[n_ + 3 + k];
      }
      return u_;
    }
    const double st = std::sin(omega_ * t), ct = std::cos(omega_ * t), w = omega_;
    for (int k = 0; k < n_ - 1; ++k) {
      const double s = st * cphase_[k] + ct * sphase_[k], c = ct * cphase_[k] - st * sphase_[k];
      const double a = amp_[k];
      const double phi_ref = a * s + gamma_, phid_ref = a * w * c, phidd_ref = -a * w * w * s;
      const double phi = x[k] - x[k + 1];
      phid_[k] = x[n_ + 2 + k] - x[n_ + 3 + k];
      u_[k] = phidd_ref + kp_ * (phi_ref - phi) + kd_ * (phid_ref - phid_[k]);
    }
    return u_;
  }

  FastSnake<N>& fast() { return fast_; }
  SnakeSystem& reference() { return ref_; }

  void initial_state(double* x) const override { ref_.initial_state(x); }
  double mass_kg() const override { return ref_.mass_kg(); }
  int breakdown_size() const override { return ref_.breakdown_size(); }
  Eigen::Vector3d position(const double* x) const override { return ref_.position(x); }
  Eigen::Vector3d attitude(const double* x) const override { return ref_.attitude(x); }
  double speed(const double* x) const override { return ref_.speed(x); }
  double forward_speed(const double* x) const override { return ref_.forward_speed(x); }
  double power(double t, const double* x) override { return ref_.power(t, x); }
  double cycle_period_s() const override { return ref_.cycle_period_s(); }
  // A drive change (gait blend) is not modelled by the fast gait: from then on the control
  // comes from SnakeSystem::control, which is exact (the benchmarks use no events).
  void apply(double t, const InputEvent& event) override {
    ref_.apply(t, event);
    if (event.gait) use_ref_control_ = true;
  }
  EnergyAudit audit(const double* x0, const double* x1, const double* q1) override {
    return ref_.audit(x0, x1, q1);
  }

 private:
  SnakeSystem ref_;
  FastSnake<N> fast_;
  int n_;
  double kp_, kd_, omega_ = 0, gamma_ = 0;
  std::vector<double> amp_, sphase_, cphase_, u_, phid_, acc_, xcache_;
  double tcache_ = 0.0, fluid_cache_ = 0.0;
  bool cache_valid_ = false, use_ref_control_ = false;
};

}  // namespace eelab::bench
