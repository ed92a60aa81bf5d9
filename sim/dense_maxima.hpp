#pragma once
// The maxima of scalar outputs m(x(t)) (speed, forward speed) located on the integrator's dense
// output, not only at the step ends (issue 14: the maximum over solver steps lay up to 4e-5 m/s
// below the true one). Within a step [ta, tb] an interior maximum is a root of m'(t) where m'
// changes sign from + to −; it is located by TOMS 748 on m'(t), as the stop event is located on
// the distance. m'(t) is the difference quotient of m on the interpolant (central inside the step,
// one-sided at its ends) with an increment of 1e-6 of the step, so any integrator works.
//
// Per step it costs one interpolation of the state (the slopes at tb, shared by all outputs; the
// slope at ta is the previous step's slope at its end); a root search (~10 slope evaluations) only
// in the steps that contain a maximum. The accuracy of the located value: a slope error ε puts the
// root δt = ε/|m''| off, and the value then differs by |m''| δt²/2 from the interpolant's maximum —
// negligible next to the interpolant's own error (the integration tolerance). Whether a step
// contains a maximum is decided by the signs at its ends: a step that holds a maximum and a
// minimum (m' + − +) is not searched (the steps are short against the gait and the interpolant is
// a polynomial of degree ≤ 5 in CVODES).

#include <Eigen/Dense>
#include <initializer_list>
#include <vector>

#include "sim/integrator.hpp"
#include "sim/robot_system.hpp"

namespace eelab {

class DenseMaxima {
 public:
  using Metric = double (RobotSystem::*)(const double* x) const;
  DenseMaxima(std::initializer_list<Metric> metrics, int state_size);

  // Starts at the state x0: the maxima so far are m(x0).
  void start(const RobotSystem& sys, const double* x0);
  // After a restart of the integrator: the slopes at the next step's start are evaluated afresh.
  void restart() { have_slopes_ = false; }
  // Takes in the integrator's last step up to t_hi (≤ t(); the end of the run if it ends inside),
  // with x_hi the state at t_hi: the values at t_hi and, where m has a maximum in
  // (t_prev(), t_hi), that maximum.
  void update(Integrator& integ, const RobotSystem& sys, double t_hi, const double* x_hi);
  // A value of output i from elsewhere (e.g. an output sample at a grid time).
  void take(int i, double value) { max_[i] = std::max(max_[i], value); }
  double value(int i) const { return max_[i]; }
  // Interior maxima located in steps so far, over all outputs (for the tests and the benchmarks).
  long located() const { return located_; }

 private:
  double at(Integrator& integ, const RobotSystem& sys, Metric m, double t);
  double slope(Integrator& integ, const RobotSystem& sys, Metric m, double t, double ta, double tb);
  static double increment(double t, double ta, double tb);

  std::vector<Metric> metrics_;
  Eigen::VectorXd x_;
  std::vector<double> max_, slope_prev_, slope_hi_;
  bool have_slopes_ = false;
  long located_ = 0;
};

}  // namespace eelab
