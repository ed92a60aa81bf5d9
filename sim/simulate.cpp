#include "sim/simulate.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "sim/robot_registry.hpp"
#include "sim/run_driver.hpp"

namespace eelab {

std::unique_ptr<RobotSystem> make_robot_system(const RunSpec& spec) { return robot_type(spec.robot).make_system(spec); }

double covered_distance(DistanceMetric metric, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double path) {
  const Eigen::Vector3d d = p1 - p0;
  switch (metric) {
    case DistanceMetric::euclidean: return d.norm();
    case DistanceMetric::x: return d.x();
    case DistanceMetric::rise: return -d.z();  // NED: up is −z
    case DistanceMetric::horizontal: return d.head<2>().norm();
    case DistanceMetric::path: return path;
  }
  return 0.0;
}

RunResult simulate(RobotSystem& sys, const StopSpec& stop, const SolverSettings& solver, const OutputSpec& output,
                   const RunHooks& hooks) {
  RunDriver driver(sys, stop, solver, output, hooks);
  driver.advance();
  return driver.finish();
}

RunResult simulate(const RunSpec& spec, const RunHooks& hooks) {
  auto sys = make_robot_system(spec);
  RunDriver driver(*sys, spec.stop, spec.solver, spec.output, hooks);
  // Scheduled input changes (a live session's record, replayed): each applies from its time on.
  for (const InputEvent& e : spec.events) {
    if (driver.advance(e.t_s)) break;
    sys->apply(driver.now(), e);
    driver.restart_at_now();
  }
  driver.advance();
  return driver.finish();
}

}  // namespace eelab
