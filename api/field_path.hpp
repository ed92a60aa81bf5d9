#pragma once
// Dotted field paths into a request, e.g. "gait.alpha_deg", "thrust.tau[0]", "links"
// (a bare snake parameter such as "links" means "snake.links"). Used by `--set` and sweeps.
#include <nlohmann/json.hpp>
#include <string>

namespace eelab::api {

// Largest array index a field path may name (the longest request array has 199 elements).
inline constexpr unsigned long kMaxFieldIndex = 255;

// JSON pointer for a dotted path; throws std::invalid_argument on a malformed path.
nlohmann::json::json_pointer field_pointer(const std::string& path);
// Set `value` at `path` in `request`, creating objects as needed. An array addressed by
// index that the request lacks is first copied from `defaults` (a normalized request), so
// "thrust.tau[0]=3000" changes one element of the default thrust.
void set_field(nlohmann::json& request, const std::string& path, const nlohmann::json& value,
               const nlohmann::json& defaults);
// The normalized default request of the request's robot (snake when absent or invalid).
nlohmann::json default_request_for(const nlohmann::json& request);
// A command-line value: JSON if it parses as JSON, otherwise a string.
nlohmann::json parse_value(const std::string& text);

}  // namespace eelab::api
