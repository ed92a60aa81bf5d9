#include "sim/dense_maximum.hpp"

#include <boost/math/tools/roots.hpp>
#include <algorithm>
#include <cmath>

namespace eelab {

DenseMaximum::DenseMaximum(Metric metric, int state_size, int quadrature_size)
    : metric_(metric), x_(state_size), q_(quadrature_size) {}

void DenseMaximum::start(const RobotSystem& sys, const double* x0) {
  max_ = (sys.*metric_)(x0);
  have_slope_ = false;
}

double DenseMaximum::at(Integrator& integ, const RobotSystem& sys, double t) {
  integ.interpolate(t, x_.data(), q_.data());
  return (sys.*metric_)(x_.data());
}

// m'(t) on the interpolant of [ta, tb]: central difference inside, one-sided at the ends.
double DenseMaximum::slope(Integrator& integ, const RobotSystem& sys, double t, double ta, double tb) {
  const double d = std::max(1e-6 * (tb - ta), 1e-13 * std::max(1.0, std::abs(t)));
  const double lo = std::max(ta, t - d), hi = std::min(tb, t + d);
  if (!(hi > lo)) return 0.0;
  return (at(integ, sys, hi) - at(integ, sys, lo)) / (hi - lo);
}

void DenseMaximum::update(Integrator& integ, const RobotSystem& sys, double t_hi) {
  const double ta = integ.t_prev();
  const double m_hi = at(integ, sys, t_hi);
  max_ = std::max(max_, m_hi);
  if (!(t_hi > ta)) return;
  const double s_hi = slope(integ, sys, t_hi, ta, t_hi);
  double s_lo = have_slope_ ? slope_prev_ : slope(integ, sys, ta, ta, t_hi);
  slope_prev_ = s_hi;
  have_slope_ = true;
  if (!(s_lo > 0.0 && s_hi < 0.0)) return;
  // The previous step's slope decided; confirm it on this step's interpolant (they differ by the
  // integration error; near a maximum at ta itself the signs may disagree, and ta was counted).
  s_lo = slope(integ, sys, ta, ta, t_hi);
  if (!(s_lo > 0.0)) return;
  auto g = [&](double t) { return slope(integ, sys, t, ta, t_hi); };
  boost::uintmax_t iters = 60;
  const auto r = boost::math::tools::toms748_solve(g, ta, t_hi, s_lo, s_hi, boost::math::tools::eps_tolerance<double>(40),
                                                   iters);
  const double tm = 0.5 * (r.first + r.second);
  max_ = std::max(max_, at(integ, sys, tm));
  ++located_;
}

}  // namespace eelab
