#include "sim/run_spec.hpp"

#include "models/angles.hpp"
#include "sim/robot_registry.hpp"

namespace eelab {

const char* to_string(RobotKind robot) { return robot_type(robot).name; }

const char* to_string(DistanceMetric metric) {
  switch (metric) {
    case DistanceMetric::euclidean: return "euclidean";
    case DistanceMetric::x: return "x";
    case DistanceMetric::rise: return "rise";
    case DistanceMetric::horizontal: return "horizontal";
    case DistanceMetric::path: return "path";
  }
  return "?";
}

GaitParams GaitSpec::to_params() const {
  return {pattern, alpha_deg * kDegToRad, omega_deg_s * kDegToRad, delta_deg * kDegToRad, gamma_deg * kDegToRad,
          profile};
}

Vector6d RovSpec::pose_si() const {
  Vector6d v = initial_pose;
  v.tail<3>() *= kDegToRad;
  return v;
}

Vector6d RovSpec::velocity_si() const {
  Vector6d v = initial_velocity;
  v.tail<3>() *= kDegToRad;
  return v;
}

}  // namespace eelab
