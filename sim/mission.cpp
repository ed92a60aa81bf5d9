#include "sim/mission.hpp"

#include <cmath>

namespace eelab {

Endurance mission_endurance(const MissionSpec& mission, const RunResult& result) {
  Endurance e;
  e.propulsion_energy_j = mission.regeneration ? result.energy_j : result.energy_positive_j;
  const double d = result.distance_m, v = result.mean_speed_m_s;
  if (!(d > 0) || !(v > 0) || !std::isfinite(d) || !std::isfinite(v)) {
    e.propulsion_j_per_m = 0;
    return e;
  }
  e.propulsion_j_per_m = e.propulsion_energy_j / mission.propulsion_efficiency / d;
  e.hotel_j_per_m = mission.hotel_w / v;
  const double total = e.propulsion_j_per_m + *e.hotel_j_per_m;
  e.total_j_per_m = total;
  if (!(total > 0) || !std::isfinite(total)) return e;
  e.range_m = mission.battery_wh * 3600.0 / total;
  e.endurance_s = *e.range_m / v;
  e.hotel_share = *e.hotel_j_per_m / total;
  return e;
}

}  // namespace eelab
