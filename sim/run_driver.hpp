#pragma once
// The run driver as a resumable object: advance(t) integrates until sim time t (or the end),
// emitting the output samples up to t, so that a caller can pace a run against the wall clock,
// pause it, or change its inputs between two calls. simulate() is advance(∞) then finish().
//
// Samples are taken at exact multiples of 1/rate_hz on the integrator's dense output; the stop
// event (distance reached) is located by root finding on the same interpolant; the state is
// checked for divergence after every step. The maxima of the speed and the forward speed are
// located on the dense output too (sim/dense_maxima.hpp), not taken at the step ends.

#include <Eigen/Dense>
#include <chrono>
#include <functional>
#include <limits>
#include <memory>

#include "sim/dense_maxima.hpp"
#include "sim/integrator.hpp"
#include "sim/robot_system.hpp"
#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

struct RunHooks;

class RunDriver {
 public:
  RunDriver(RobotSystem& system, const StopSpec& stop, const SolverSettings& solver, const OutputSpec& output,
            const RunHooks& hooks);
  ~RunDriver();

  // Integrates until sim time t_target or the end of the run; true once the run has ended.
  bool advance(double t_target = std::numeric_limits<double>::infinity());
  bool done() const { return done_; }
  // Sim time up to which samples have been emitted (the run's "now").
  double now() const { return t_now_; }
  // State at now() (size state_size) and quadratures at now().
  const Eigen::VectorXd& state_now();
  const Eigen::VectorXd& quadratures_now();
  // Restarts the integrator from the state at now(), discarding what it computed beyond it.
  // Call after changing the system's inputs, so that they apply from the next step.
  void restart_at_now();
  // Ends the run as cancelled at now() (e.g. a stop request).
  void cancel();
  // The result (call once, after done()).
  RunResult finish();

 private:
  void visit(double t_to);
  void emit(double t);
  Sample sample_at(double t);
  double distance_now();
  void at(double t);

  RobotSystem& sys_;
  StopSpec stop_;
  SolverSettings solver_;
  OutputSpec output_;
  const RunHooks& hooks_;
  std::unique_ptr<Integrator> integ_;
  DenseMaxima maxima_;  // 0: speed, 1: forward speed
  RunResult res_;
  Eigen::VectorXd x0_, x_, q_, x_now_, q_now_, x_good_, q_good_;
  Eigen::Vector3d p0_;
  double dt_out_ = 0, period_ = 0;
  long next_sample_ = 0, next_cycle_ = 1;
  double last_cycle_start_energy_ = 0, cycle_energy_ = 0;
  bool have_cycle_ = false;
  double t_good_ = 0, t_end_ = 0, t_now_ = 0, g_prev_ = 0;
  double step_a_ = 0, step_b_ = 0;  // the integrator's last step, still to be visited up to step_b_
  bool stepped_ = false, ending_ = false, done_ = false, finished_ = false;
  SolverStats stats_before_restarts_;
  RunStatus status_ = RunStatus::time_limit;
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace eelab
