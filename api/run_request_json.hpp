#pragma once
// The run request, version 1 (JSON, unit-suffixed names, SI except angles in degrees):
// parse and validate it into a RunSpec, write a RunSpec back as the complete request with every
// default filled in, and hash that normalized form.

#include <nlohmann/json.hpp>
#include <string>

#include "api/problem.hpp"
#include "sim/run_spec.hpp"

namespace eelab::api {

// Most output samples one run may keep (output.rate_hz · stop.max_time_s is checked against
// it): 200 000 rows of 11 doubles, 17.6 MB in memory and in the stored blob.
inline constexpr long kMaxSampleRows = 200'000;

// Throws ProblemError (422) listing every invalid or unknown field.
RunSpec parse_run_request(const nlohmann::json& request);
// As above, from text; malformed JSON is a ProblemError with status 400.
RunSpec parse_run_request_text(const std::string& text);

// The complete request for `spec` (every field present, defaults filled in).
nlohmann::json normalized_request(const RunSpec& spec);
// A gait as its JSON object (the "gait" section).
nlohmann::json gait_json(const GaitSpec& gait);
// The drive of `spec` before any input change (the snake's gait, the ROV's thrust).
InputEvent initial_drive(const RunSpec& spec);
// Reads the input changes of a live session ({"gait": {...}, "blend_s": s} for the snake,
// {"thrust": {"tau": [...]}} for the ROV) over the current drive; throws ProblemError (422).
InputEvent parse_input_change(const nlohmann::json& body, const RunSpec& spec, const InputEvent& drive);
// Stable 64-bit FNV-1a hash of the normalized request, as 16 hex digits.
std::string request_hash(const RunSpec& spec);

}  // namespace eelab::api
