#include "optimize/result_fields.hpp"

#include <algorithm>
#include <cmath>

namespace eelab::optimize {

const std::vector<std::string>& result_fields() {
  static const std::vector<std::string> fields = {"cot",
                                                  "energy_j",
                                                  "energy_abs_j",
                                                  "energy_positive_j",
                                                  "mean_power_w",
                                                  "mean_speed_m_s",
                                                  "max_speed_m_s",
                                                  "max_forward_speed_m_s",
                                                  "time_s",
                                                  "distance_m",
                                                  "cycle_energy_j",
                                                  "cycle_power_w",
                                                  "energy_balance_residual",
                                                  "endurance.range_m",
                                                  "endurance.endurance_s",
                                                  "endurance.propulsion_j_per_m",
                                                  "endurance.hotel_j_per_m",
                                                  "endurance.total_j_per_m",
                                                  "endurance.hotel_share"};
  return fields;
}

bool is_result_field(const std::string& field) {
  const auto& f = result_fields();
  return std::find(f.begin(), f.end(), field) != f.end();
}

bool needs_mission(const std::string& field) { return field.rfind("endurance.", 0) == 0; }

std::optional<double> result_value(const nlohmann::json& result, const std::string& field) {
  const nlohmann::json* v = &result;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = field.find('.', start);
    const std::string key = field.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!v->is_object() || !v->contains(key)) return std::nullopt;
    v = &(*v)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!v->is_number()) return std::nullopt;
  const double d = v->get<double>();
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

}  // namespace eelab::optimize
