#pragma once
// Mission figures of a run: how far and how long a robot gets on its battery when it swims as in
// the run (issue 16). The run gives the mechanical energy per metre; the mission adds the
// electrical conversion (propulsion efficiency), the constant hotel load (electronics, sensors)
// and the battery:
//   propulsion energy per metre  e_p = E / eta / d   (E = energy_positive_j, or energy_j with
//                                                      regeneration), d = distance_m
//   hotel energy per metre       e_h = hotel_w / mean_speed_m_s
//   range_m     = battery_wh * 3600 / (e_p + e_h)
//   endurance_s = range_m / mean_speed_m_s
//   hotel_share = e_h / (e_p + e_h)
// A run that did not move (d <= 0 or mean speed <= 0), or whose total energy per metre is not
// positive (a regenerating run that gained energy), has no range: the figures are absent.

#include <optional>

#include "sim/run_result.hpp"

namespace eelab {

struct MissionSpec {
  double battery_wh = 100.0;           // usable battery energy [Wh]
  double hotel_w = 5.0;                // constant electrical load besides propulsion [W]
  double propulsion_efficiency = 0.5;  // electrical -> actuator (mechanical) energy, 0 < eta <= 1
  bool regeneration = false;           // negative actuator power charges the battery
};

struct Endurance {
  double propulsion_energy_j = 0;       // E used in e_p (energy_positive_j or energy_j)
  double propulsion_j_per_m = 0;        // e_p [J/m]
  std::optional<double> hotel_j_per_m;  // e_h [J/m]; absent when the mean speed is 0
  std::optional<double> total_j_per_m;  // e_p + e_h
  std::optional<double> range_m, endurance_s, hotel_share;
};

// The figures for `result` under `mission` (see above); the optional members are absent when
// the run has no range.
Endurance mission_endurance(const MissionSpec& mission, const RunResult& result);

}  // namespace eelab
