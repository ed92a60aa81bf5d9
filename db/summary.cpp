#include "db/summary.hpp"

#include "db/errors.hpp"

namespace eelab::db {

namespace {

using nlohmann::json;

const json* at(const json& doc, std::initializer_list<const char*> path) {
  const json* j = &doc;
  for (const char* key : path) {
    if (!j->is_object()) return nullptr;
    auto it = j->find(key);
    if (it == j->end()) return nullptr;
    j = &*it;
  }
  return j;
}

std::optional<double> number(const json& doc, std::initializer_list<const char*> path) {
  const json* j = at(doc, path);
  if (!j || !j->is_number()) return std::nullopt;
  return j->get<double>();
}

std::optional<std::string> text(const json& doc, std::initializer_list<const char*> path) {
  const json* j = at(doc, path);
  if (!j || !j->is_string()) return std::nullopt;
  return j->get<std::string>();
}

}  // namespace

std::string robot_of_request(const json& normalized_request) {
  // Which robots exist is the registry's (sim/, api/), checked at the API; the store keeps the
  // name as text (the CHECK of runs.robot: 1 to 64 bytes).
  auto robot = text(normalized_request, {"robot"});
  if (!robot || robot->empty() || robot->size() > 64)
    throw ValidationError("normalized_request.robot", robot.value_or(""), "a robot name, 1 to 64 bytes");
  return *robot;
}

void summarize_request(const json& req, RunSummary& out) {
  // Each column from its place in the normalized request; a robot's sections are only in its own
  // requests (api/robot_registry.hpp lists the columns each robot fills), so no robot is named here.
  if (const json* links = at(req, {"snake", "links"}); links && links->is_number_integer())
    out.links = links->get<std::int64_t>();
  out.pattern = text(req, {"gait", "pattern"});
  out.alpha_deg = number(req, {"gait", "alpha_deg"});
  out.omega_deg_s = number(req, {"gait", "omega_deg_s"});
  out.delta_deg = number(req, {"gait", "delta_deg"});
  out.gamma_deg = number(req, {"gait", "gamma_deg"});
  if (const json* tau = at(req, {"thrust", "tau"}); tau && tau->is_array() && !tau->empty() && (*tau)[0].is_number())
    out.tau_x_n = (*tau)[0].get<double>();
  out.solver_method = text(req, {"solver", "method"});
  out.rtol = number(req, {"solver", "rtol"});
}

void summarize_result(const json& res, RunSummary& out) {
  out.distance_m = number(res, {"distance_m"});
  out.time_s = number(res, {"time_s"});
  out.energy_j = number(res, {"energy_j"});
  out.cot = number(res, {"cot"});
  out.mean_power_w = number(res, {"mean_power_w"});
  out.mean_speed_m_s = number(res, {"mean_speed_m_s"});
  out.energy_balance_residual = number(res, {"energy_balance_residual"});
}

}  // namespace eelab::db
