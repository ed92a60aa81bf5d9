#include "api/presets.hpp"

#include "api/robot_registry.hpp"

namespace eelab::api {

nlohmann::json preset_snake() { return snake_robot().preset(); }

nlohmann::json preset_rov() { return rov_robot().preset(); }

nlohmann::json presets() {
  nlohmann::json all = nlohmann::json::object();
  for (const RobotDescriptor* d : robots()) all[d->name()] = d->preset();
  return all;
}

const nlohmann::json* preset_named(const std::string& name) {
  static const nlohmann::json all = presets();
  return all.contains(name) ? &all[name] : nullptr;
}

std::string preset_list() {
  std::string names;
  for (const RobotDescriptor* d : robots()) names += (names.empty() ? "" : ", ") + std::string(d->name());
  return names;
}

}  // namespace eelab::api
