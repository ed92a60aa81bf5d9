#include "api/run_result_json.hpp"

#include <cstdio>

#include "api/csv.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "api/version.hpp"
#include "models/angles.hpp"
#include "sim/mission.hpp"

namespace eelab::api {

using nlohmann::json;

namespace {
json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
}  // namespace

json result_json(const RunSpec& spec, const RunResult& r) {
  json j;
  j["status"] = to_string(r.status);
  j["reached"] = r.reached;
  j["message"] = r.message;
  j["time_s"] = r.time_s;
  j["distance_m"] = r.distance_m;
  j["energy_j"] = r.energy_j;
  j["energy_abs_j"] = r.energy_abs_j;
  j["energy_positive_j"] = r.energy_positive_j;
  j["mass_kg"] = r.mass_kg;
  j["cot"] = optional_number(r.cot);
  j["mean_power_w"] = r.mean_power_w;
  j["mean_speed_m_s"] = r.mean_speed_m_s;
  j["max_speed_m_s"] = r.max_speed_m_s;
  j["energy_balance_residual"] = r.audit.residual;
  j["energy_balance"] = {{"actuator_work_j", r.audit.actuator_work_j},
                         {"kinetic_rigid_change_j", r.audit.kinetic_rigid_change_j},
                         {"kinetic_added_change_j", r.audit.kinetic_added_change_j},
                         {"potential_change_j", r.audit.potential_change_j},
                         {"dissipated_j", r.audit.dissipated_j}};
  j["solver"] = {{"method", to_string(r.solver.method)},
                 {"rtol", r.solver.rtol},
                 {"atol", r.solver.atol},
                 {"steps", r.stats.steps},
                 {"rhs_evals", r.stats.rhs_evals},
                 {"jacobian_evals", r.stats.jacobian_evals},
                 {"failed_steps", r.stats.failed_steps}};
  robot(spec.robot).write_result(r, j);
  if (spec.mission) {
    const Endurance e = mission_endurance(*spec.mission, r);
    j["endurance"] = {{"propulsion_energy_j", e.propulsion_energy_j},
                      {"propulsion_j_per_m", e.hotel_j_per_m ? json(e.propulsion_j_per_m) : json(nullptr)},
                      {"hotel_j_per_m", optional_number(e.hotel_j_per_m)},
                      {"total_j_per_m", optional_number(e.total_j_per_m)},
                      {"range_m", optional_number(e.range_m)},
                      {"endurance_s", optional_number(e.endurance_s)},
                      {"hotel_share", optional_number(e.hotel_share)}};
  }
  j["version"] = version_json();
  j["request_hash"] = request_hash(spec);
  // A live session's input changes, in request form: POST the request with these "events" to replay it.
  if (!spec.events.empty()) j["input_events"] = normalized_request(spec)["events"];
  return j;
}

const std::vector<std::string>& sample_columns() {
  static const std::vector<std::string> cols = {"t_s",     "x_m",       "y_m",     "z_m",      "roll_deg",  "pitch_deg",
                                                "yaw_deg", "speed_m_s", "power_w", "energy_j", "distance_m"};
  return cols;
}

std::vector<double> sample_values(const std::vector<Sample>& samples) {
  std::vector<double> v;
  v.reserve(samples.size() * sample_columns().size());
  for (const auto& s : samples)
    for (double x : {s.t_s, s.x_m, s.y_m, s.z_m, s.roll_rad * kRadToDeg, s.pitch_rad * kRadToDeg, s.yaw_rad * kRadToDeg,
                     s.speed_m_s, s.power_w, s.energy_j, s.distance_m})
      v.push_back(x);
  return v;
}

void write_table_csv_header(std::ostream& out, const std::vector<std::string>& columns) {
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << csv_field(columns[c]);
  out << "\n";
}

void write_table_csv_rows(std::ostream& out, std::size_t nc, const std::vector<double>& values, std::size_t every,
                          std::size_t first, std::size_t last) {
  if (nc == 0) return;
  const std::size_t rows = values.size() / nc;
  if (every == 0) every = 1;
  char num[32];
  for (std::size_t r = first; r < last && r < rows; ++r) {
    if (r % every != 0 && r + 1 != rows) continue;
    for (std::size_t c = 0; c < nc; ++c) {
      std::snprintf(num, sizeof num, "%.17g", values[r * nc + c]);
      if (c) out << ',';
      out << num;
    }
    out << '\n';
  }
}

void write_table_csv(std::ostream& out, const std::vector<std::string>& columns, const std::vector<double>& values,
                     std::size_t every) {
  write_table_csv_header(out, columns);
  const std::size_t nc = columns.size();
  write_table_csv_rows(out, nc, values, every, 0, nc ? values.size() / nc : 0);
}

void write_samples_csv(std::ostream& out, const std::vector<Sample>& samples) {
  write_table_csv(out, sample_columns(), sample_values(samples));
}

}  // namespace eelab::api
