#pragma once
// The maximum of a scalar output m(x(t)) (speed, forward speed) located on the integrator's dense
// output, not only at the step ends (issue 14: the maximum over solver steps lay up to 4e-5 m/s
// below the true one). Within a step [ta, tb] an interior maximum is a root of m'(t) where m'
// changes sign from + to −; it is located by TOMS 748 on m'(t), as the stop event is located on
// the distance. m'(t) is the difference quotient of m on the interpolant (central inside the step,
// one-sided at its ends) with an increment of 1e-6 of the step, so any integrator works.
//
// Per step it costs one interpolation more (the slope at tb; the slope at ta is the previous
// step's slope at its end); a root search (~10 slope evaluations) only in the steps that contain
// a maximum. The accuracy of the located value: a slope error ε puts the root δt = ε/|m''| off,
// and the value then differs by |m''| δt²/2 from the interpolant's maximum — negligible next to
// the interpolant's own error (the integration tolerance). Whether a step contains a maximum is
// decided by the signs at its ends: a step that holds a maximum and a minimum (m' + − +) is not
// searched (the steps are short against the gait and the interpolant is a polynomial of degree
// ≤ 5 in CVODES).

#include <Eigen/Dense>

#include "sim/integrator.hpp"
#include "sim/robot_system.hpp"

namespace eelab {

class DenseMaximum {
 public:
  using Metric = double (RobotSystem::*)(const double* x) const;
  DenseMaximum(Metric metric, int state_size, int quadrature_size);

  // Starts at the state x0: the maximum so far is m(x0).
  void start(const RobotSystem& sys, const double* x0);
  // After a restart of the integrator: the slope at the next step's start is evaluated afresh.
  void restart() { have_slope_ = false; }
  // Takes in the integrator's last step up to t_hi (≤ t(); the end of the run if it ends inside):
  // the values at t_hi and, if m has a maximum in (t_prev(), t_hi), that maximum.
  void update(Integrator& integ, const RobotSystem& sys, double t_hi);
  // A value from elsewhere (e.g. an output sample at a grid time).
  void take(double value) { max_ = std::max(max_, value); }
  double value() const { return max_; }
  // Interior maxima located in steps so far (for the tests and the benchmarks).
  long located() const { return located_; }

 private:
  double at(Integrator& integ, const RobotSystem& sys, double t);
  double slope(Integrator& integ, const RobotSystem& sys, double t, double ta, double tb);

  Metric metric_;
  Eigen::VectorXd x_, q_;
  double max_ = 0.0, slope_prev_ = 0.0;
  bool have_slope_ = false;
  long located_ = 0;
};

}  // namespace eelab
