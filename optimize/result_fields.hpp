#pragma once
// The numeric fields of a result document (api/run_result_json.hpp) that an objective or a
// constraint may name, and reading one of them from a result.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace eelab::optimize {

// "cot", "energy_j", ..., "endurance.range_m", ... (dotted for the endurance section).
const std::vector<std::string>& result_fields();
bool is_result_field(const std::string& field);
// True for the endurance.* fields: the base request needs a "mission" section.
bool needs_mission(const std::string& field);
// The field's value in `result`; nothing when it is null, absent or not a finite number.
std::optional<double> result_value(const nlohmann::json& result, const std::string& field);

}  // namespace eelab::optimize
