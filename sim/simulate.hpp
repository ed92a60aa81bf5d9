#pragma once
// The run driver: integrates a RobotSystem step by step, samples it at the output rate on the
// integrator's dense output, locates the stop event (distance reached) by root finding on
// the same interpolant, checks for divergence after every step and assembles the result.

#include <atomic>
#include <functional>
#include <memory>

#include "sim/robot_system.hpp"
#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

struct RunHooks {
  const std::atomic<bool>* cancel = nullptr;                      // set to stop the run (status cancelled)
  std::function<void(const Sample&, const double* x)> on_sample;  // every output sample, with the state
  bool keep_samples = true;                                       // store samples in the result
};

std::unique_ptr<RobotSystem> make_robot_system(const RunSpec& spec);

// Distance covered from position p0 to p1 under a metric; `path` is the integrated path length.
double covered_distance(DistanceMetric metric, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double path);

RunResult simulate(RobotSystem& system, const StopSpec& stop, const SolverSettings& solver, const OutputSpec& output,
                   const RunHooks& hooks = {});
RunResult simulate(const RunSpec& spec, const RunHooks& hooks = {});

}  // namespace eelab
