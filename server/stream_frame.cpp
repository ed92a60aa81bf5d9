#include "server/stream_frame.hpp"

#include "api/json_text.hpp"
#include "api/robot_registry.hpp"

namespace eelab::server {

using nlohmann::json;

std::shared_ptr<const std::string> encode_frame(const json& frame, unsigned fields, bool msgpack) {
  const json* out = &frame;
  json filtered;
  if (fields != kAllFields && frame.value("type", "") == "state") {
    filtered = frame;
    // The robots' frame keys by their field group (api/robot_registry.hpp).
    for (const api::RobotDescriptor* robot : api::robots())
      for (const auto& [key, group] : robot->frame_keys) {
        const unsigned bit = group == "pose" ? kPose : group == "links" ? kLinks : group == "joints" ? kJoints : 0u;
        if (bit && !(fields & bit)) filtered.erase(key);
      }
    if (!(fields & kSpeed)) filtered.erase("speed_m_s");
    if (!(fields & kPower)) filtered.erase("power_w");
    if (!(fields & kEnergy)) filtered.erase("energy_j");
    out = &filtered;
  }
  if (msgpack) {
    const auto bytes = json::to_msgpack(*out);
    return std::make_shared<const std::string>(bytes.begin(), bytes.end());
  }
  return std::make_shared<const std::string>(api::dump_json_text(*out));
}

}  // namespace eelab::server
