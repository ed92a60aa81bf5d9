#include "api/presets.hpp"

#include "api/run_request_json.hpp"

namespace eelab::api {

nlohmann::json preset_snake() {
  RunSpec spec;  // the defaults are the paper's
  spec.robot = RobotKind::snake;
  return normalized_request(spec);
}

nlohmann::json preset_rov() {
  return normalized_request(parse_run_request(nlohmann::json{{"robot", "rov"}}));
}

nlohmann::json presets() { return {{"snake", preset_snake()}, {"rov", preset_rov()}}; }

}  // namespace eelab::api
