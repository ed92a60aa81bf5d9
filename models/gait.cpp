#include "models/gait.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace eelab {

Eigen::VectorXd gait_profile(const GaitParams& gait, int links) {
  const int joints = links - 1;
  Eigen::VectorXd g(joints);
  for (int k = 0; k < joints; ++k) {
    const int i = k + 1;
    switch (gait.pattern) {
      case GaitPattern::lateral: g[k] = 1.0; break;
      case GaitPattern::eel: g[k] = double(links - i) / double(links + 1); break;
      case GaitPattern::custom:
        if (static_cast<int>(gait.profile.size()) != joints)
          throw std::invalid_argument("custom gait profile needs one value per joint");
        g[k] = gait.profile[k];
        break;
    }
  }
  return g;
}

Gait::Gait(const GaitParams& params, int links)
    : params_(params), from_(params), links_(links), amplitude_(params.alpha_rad * gait_profile(params, links)),
      amplitude_from_(amplitude_) {}

namespace {
// Quintic blend s(u) with its derivatives in u, and its integral S(u) = ∫₀ᵘ s.
struct Blend {
  double s, ds, dds, S;
};
Blend blend_at(double u) {
  if (u >= 1.0) return {1.0, 0.0, 0.0, 0.5};
  const double u2 = u * u, u3 = u2 * u;
  return {u3 * (10 - 15 * u + 6 * u2), 30 * u2 * (1 - 2 * u + u2), 60 * u * (1 - 3 * u + 2 * u2),
          u2 * u2 * (2.5 - 3 * u + u2)};
}
}  // namespace

void Gait::reference(double t, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> phi_dot,
                     Eigen::Ref<Eigen::VectorXd> phi_ddot) const {
  const double w1 = params_.omega_rad_s;
  if (blend_ <= 0.0 || t >= t0_ + blend_) {
    // Steady gait: Θ = Θ(end of blend) + ω (t − t_end); with no change at all Θ = ω t.
    const double t_end = t0_ + std::max(blend_, 0.0);
    const double theta_end =
        blend_ > 0.0 ? theta0_ + blend_ * (from_.omega_rad_s + 0.5 * (w1 - from_.omega_rad_s)) : theta0_;
    const double theta = theta_end + w1 * (t - t_end);
    for (Eigen::Index k = 0; k < amplitude_.size(); ++k) {
      const double arg = theta + k * params_.delta_rad;
      const double sn = std::sin(arg), cs = std::cos(arg);
      phi[k] = amplitude_[k] * sn + params_.gamma_rad;
      phi_dot[k] = amplitude_[k] * w1 * cs;
      phi_ddot[k] = -amplitude_[k] * w1 * w1 * sn;
    }
    return;
  }
  const double T = blend_, u = (t - t0_) / T;
  const Blend b = blend_at(std::max(u, 0.0));
  const double s = b.s, ds = b.ds / T, dds = b.dds / (T * T);
  const double w0 = from_.omega_rad_s, dw = w1 - w0;
  const double theta = theta0_ + w0 * (t - t0_) + dw * T * b.S, dtheta = w0 + dw * s, ddtheta = dw * ds;
  const double dd = params_.delta_rad - from_.delta_rad, dg = params_.gamma_rad - from_.gamma_rad;
  const double delta = from_.delta_rad + s * dd, ddelta = ds * dd, dddelta = dds * dd;
  const double gamma = from_.gamma_rad + s * dg, dgamma = ds * dg, ddgamma = dds * dg;
  for (Eigen::Index k = 0; k < amplitude_.size(); ++k) {
    const double da = amplitude_[k] - amplitude_from_[k];
    const double A = amplitude_from_[k] + s * da, dA = ds * da, ddA = dds * da;
    const double P = theta + k * delta, dP = dtheta + k * ddelta, ddP = ddtheta + k * dddelta;
    const double sn = std::sin(P), cs = std::cos(P);
    phi[k] = A * sn + gamma;
    phi_dot[k] = dA * sn + A * dP * cs + dgamma;
    phi_ddot[k] = ddA * sn + 2 * dA * dP * cs + A * ddP * cs - A * dP * dP * sn + ddgamma;
  }
}

void Gait::change(double t_change, const GaitParams& params, double blend_s) {
  // Freeze the reference at t_change as the start of the new blend.
  const double T = blend_, u = T > 0 ? (t_change - t0_) / T : 1.0;
  double theta_c;
  Eigen::VectorXd amp_c = amplitude_;
  GaitParams from_c = params_;
  if (T > 0 && u < 1.0) {
    // A change during a blend: start from the blended values at t_change.
    const Blend b = blend_at(std::max(u, 0.0));
    theta_c = theta0_ + from_.omega_rad_s * (t_change - t0_) + (params_.omega_rad_s - from_.omega_rad_s) * T * b.S;
    amp_c = amplitude_from_ + b.s * (amplitude_ - amplitude_from_);
    from_c.omega_rad_s = from_.omega_rad_s + b.s * (params_.omega_rad_s - from_.omega_rad_s);
    from_c.delta_rad = from_.delta_rad + b.s * (params_.delta_rad - from_.delta_rad);
    from_c.gamma_rad = from_.gamma_rad + b.s * (params_.gamma_rad - from_.gamma_rad);
  } else {
    const double t_end = t0_ + std::max(T, 0.0);
    const double theta_end =
        T > 0 ? theta0_ + T * (from_.omega_rad_s + 0.5 * (params_.omega_rad_s - from_.omega_rad_s)) : theta0_;
    theta_c = theta_end + params_.omega_rad_s * (t_change - t_end);
  }
  from_ = from_c;
  amplitude_from_ = amp_c;
  params_ = params;
  amplitude_ = params.alpha_rad * gait_profile(params, links_);
  t0_ = t_change;
  blend_ = blend_s;
  theta0_ = theta_c;
}

double Gait::period_s() const { return 2.0 * std::numbers::pi / params_.omega_rad_s; }

}  // namespace eelab
