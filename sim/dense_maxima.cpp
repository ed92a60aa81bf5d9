#include "sim/dense_maxima.hpp"

#include <boost/math/tools/roots.hpp>
#include <algorithm>
#include <cmath>

namespace eelab {

DenseMaxima::DenseMaxima(std::initializer_list<Metric> metrics, int state_size)
    : metrics_(metrics), x_(state_size), max_(metrics.size()), slope_prev_(metrics.size()), slope_hi_(metrics.size()) {}

void DenseMaxima::start(const RobotSystem& sys, const double* x0) {
  for (std::size_t i = 0; i < metrics_.size(); ++i) max_[i] = (sys.*metrics_[i])(x0);
  have_slopes_ = false;
}

double DenseMaxima::increment(double t, double ta, double tb) {
  return std::max(1e-6 * (tb - ta), 1e-13 * std::max(1.0, std::abs(t)));
}

double DenseMaxima::at(Integrator& integ, const RobotSystem& sys, Metric m, double t) {
  integ.interpolate(t, x_.data(), nullptr);
  return (sys.*m)(x_.data());
}

// m'(t) on the interpolant of [ta, tb]: central difference inside, one-sided at the ends.
double DenseMaxima::slope(Integrator& integ, const RobotSystem& sys, Metric m, double t, double ta, double tb) {
  const double d = increment(t, ta, tb);
  const double lo = std::max(ta, t - d), hi = std::min(tb, t + d);
  if (!(hi > lo)) return 0.0;
  return (at(integ, sys, m, hi) - at(integ, sys, m, lo)) / (hi - lo);
}

void DenseMaxima::update(Integrator& integ, const RobotSystem& sys, double t_hi, const double* x_hi) {
  const double ta = integ.t_prev();
  const std::size_t k = metrics_.size();
  for (std::size_t i = 0; i < k; ++i) {
    slope_hi_[i] = (sys.*metrics_[i])(x_hi);  // m(t_hi) for now
    max_[i] = std::max(max_[i], slope_hi_[i]);
  }
  if (!(t_hi > ta)) return;
  // The slopes at t_hi, one-sided, from one interpolation shared by every output.
  const double lo = std::max(ta, t_hi - increment(t_hi, ta, t_hi));
  integ.interpolate(lo, x_.data(), nullptr);
  for (std::size_t i = 0; i < k; ++i) slope_hi_[i] = (slope_hi_[i] - (sys.*metrics_[i])(x_.data())) / (t_hi - lo);
  for (std::size_t i = 0; i < k; ++i) {
    const Metric m = metrics_[i];
    const double s_hi = slope_hi_[i];
    double s_lo = have_slopes_ ? slope_prev_[i] : slope(integ, sys, m, ta, ta, t_hi);
    slope_prev_[i] = s_hi;
    if (!(s_lo > 0.0 && s_hi < 0.0)) continue;
    // The previous step's slope decided; confirm it on this step's interpolant (they differ by the
    // integration error; near a maximum at ta itself the signs may disagree, and ta was counted).
    s_lo = slope(integ, sys, m, ta, ta, t_hi);
    if (!(s_lo > 0.0)) continue;
    auto g = [&](double t) { return slope(integ, sys, m, t, ta, t_hi); };
    boost::uintmax_t iters = 60;
    const auto r = boost::math::tools::toms748_solve(g, ta, t_hi, s_lo, s_hi,
                                                     boost::math::tools::eps_tolerance<double>(40), iters);
    max_[i] = std::max(max_[i], at(integ, sys, m, 0.5 * (r.first + r.second)));
    ++located_;
  }
  have_slopes_ = true;
}

}  // namespace eelab
