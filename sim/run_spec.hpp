#pragma once
// A run as plain values: which robot, its parameters, its drive (gait or thrust), when to stop,
// how to integrate and how often to sample. api/ fills it from JSON and validates it.

#include <optional>
#include <vector>

#include "models/gait.hpp"
#include "models/rov_model.hpp"
#include "models/snake_params.hpp"
#include "sim/integrator.hpp"
#include "sim/mission.hpp"

namespace eelab {

enum class RobotKind { snake, rov };
enum class DistanceMetric { euclidean, x, rise, horizontal, path };

struct StopSpec {
  double distance_m = 4.0;
  DistanceMetric metric = DistanceMetric::euclidean;
  double max_time_s = 1000.0;
};

struct OutputSpec {
  double rate_hz = 50.0;  // 0: no time series
};

// Gait values as the user gives them (degrees), so that a request written back is the
// request read; to_params() converts to the model's radians.
struct GaitSpec {
  GaitPattern pattern = GaitPattern::lateral;
  double alpha_deg = 30.0, omega_deg_s = 120.0, delta_deg = 40.0, gamma_deg = 0.0;
  std::vector<double> profile;  // g(i,n) for the custom pattern, n−1 values
  GaitParams to_params() const;
};

struct SnakeSpec {
  SnakeParams params;
  double kp = 200.0;  // joint PD gains, u = φ̈* + kp (φ* − φ) + kd (φ̇* − φ̇)
  double kd = 5.0;
  GaitSpec gait;
};

struct RovSpec {
  RovParams params;
  Vector6d tau = (Vector6d() << 2000, 0, 0, 0, 0, 0).finished();  // body-frame thrust [N, N, N, N m, N m, N m]
  Vector6d initial_pose = Vector6d::Zero();                       // η(0): [m, m, m, deg, deg, deg]
  Vector6d initial_velocity = (Vector6d() << 0, 0, -2, 0, 0, 0).finished();  // ν(0): [m/s ×3, deg/s ×3]
  Vector6d pose_si() const;                                                  // angles in rad
  Vector6d velocity_si() const;                                              // rates in rad/s
};

// A change of the drive at sim time t_s (a live session's input change, or a scheduled one):
// new gait values for the snake, blended over blend_s, or a new thrust for the ROV (a step).
struct InputEvent {
  double t_s = 0.0;
  std::optional<GaitSpec> gait;
  std::optional<Vector6d> tau;
  double blend_s = 0.5;
  // The drive after `change`: what it gives replaces what this holds.
  void merge(const InputEvent& change) {
    if (change.gait) gait = change.gait;
    if (change.tau) tau = change.tau;
  }
};

struct RunSpec {
  RobotKind robot = RobotKind::snake;
  SnakeSpec snake;
  RovSpec rov;
  StopSpec stop;
  SolverSettings solver;
  OutputSpec output;
  std::vector<InputEvent> events;         // in increasing t_s
  std::optional<double> realtime_factor;  // server sessions: sim seconds per wall second
  std::optional<MissionSpec> mission;     // battery and hotel load: the result gets "endurance"
};

const char* to_string(RobotKind robot);
const char* to_string(DistanceMetric metric);

}  // namespace eelab
