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
    : params_(params),
      amplitude_(params.alpha_rad * gait_profile(params, links)),
      phase_(Eigen::VectorXd::LinSpaced(links - 1, 0.0, (links - 2) * params.delta_rad)) {}

void Gait::reference(double t, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> phi_dot,
                     Eigen::Ref<Eigen::VectorXd> phi_ddot) const {
  const double w = params_.omega_rad_s;
  for (Eigen::Index k = 0; k < amplitude_.size(); ++k) {
    const double arg = w * t + phase_[k];
    const double s = std::sin(arg), c = std::cos(arg);
    phi[k] = amplitude_[k] * s + params_.gamma_rad;
    phi_dot[k] = amplitude_[k] * w * c;
    phi_ddot[k] = -amplitude_[k] * w * w * s;
  }
}

double Gait::period_s() const { return 2.0 * std::numbers::pi / params_.omega_rad_s; }

}  // namespace eelab
