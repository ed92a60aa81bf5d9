#pragma once
// The outcome of one run: status, distance, energies (J), COT, the energy-balance audit,
// solver statistics and the sampled time series.

#include <optional>
#include <string>
#include <vector>

#include "sim/integrator.hpp"

namespace eelab {

enum class RunStatus { completed, time_limit, diverged, cancelled };
const char* to_string(RunStatus status);

// Energy balance of a run (all in J): actuator work = ΔKE_rigid + ΔKE_added + ΔU + dissipated.
// residual = |work − (ΔKE_rigid + ΔKE_added + ΔU + dissipated)| / max(∫|P| dt, |ΔKE| + |ΔU| + |dissipated|).
struct EnergyAudit {
  double actuator_work_j = 0, kinetic_rigid_change_j = 0, kinetic_added_change_j = 0, potential_change_j = 0,
         dissipated_j = 0, residual = 0;
};

// One output sample. Snake: (x, y) = CM, yaw = heading θ̄, z = roll = pitch = 0.
// ROV: NED position and zyx Euler angles. Angles in rad.
struct Sample {
  double t_s, x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad, speed_m_s, power_w, energy_j, distance_m;
};

struct RunResult {
  RunStatus status = RunStatus::diverged;
  bool reached = false;
  std::string message;
  double time_s = 0, distance_m = 0, energy_j = 0, energy_abs_j = 0, energy_positive_j = 0;
  double mass_kg = 0;
  std::optional<double> cot;  // E / (m g d); absent when d ≤ 0
  double mean_power_w = 0, mean_speed_m_s = 0, max_speed_m_s = 0;
  EnergyAudit audit;
  SolverSettings solver;
  SolverStats stats;
  Sample final_sample{};
  std::vector<double> breakdown_energy_j;               // per joint (snake) or per DOF (ROV)
  std::optional<double> cycle_energy_j, cycle_power_w;  // snake: last full gait cycle
  double max_forward_speed_m_s = 0;                     // snake v̄_t, ROV surge u
  double wall_time_s = 0;
  std::vector<Sample> samples;
};

constexpr double kGravity = 9.81;  // g in COT = E / (m g d)

}  // namespace eelab
