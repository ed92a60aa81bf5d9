#pragma once
// Documents -> summary columns. The request fields come from the normalized request
// (api::normalized_request), the result fields from the result document (api::result_json).
// Fields missing from a document are left empty, so documents of later versions still store.

#include <nlohmann/json.hpp>
#include <string>

#include "db/records.hpp"

namespace eelab::db {

// "robot" of a normalized request; throws ValidationError when it is missing, empty or longer
// than 64 bytes (which robots exist is the registry's, checked at the API).
std::string robot_of_request(const nlohmann::json& normalized_request);

// Fills links, pattern, alpha_deg, omega_deg_s, delta_deg, gamma_deg (snake), tau_x_n (ROV:
// thrust.tau[0]), solver_method and rtol.
void summarize_request(const nlohmann::json& normalized_request, RunSummary& out);

// Fills distance_m, time_s, energy_j, cot, mean_power_w, mean_speed_m_s, energy_balance_residual.
void summarize_result(const nlohmann::json& result, RunSummary& out);

}  // namespace eelab::db
