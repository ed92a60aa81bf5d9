#include "sim/robot_registry.hpp"

#include <stdexcept>

#include "sim/rov_system.hpp"
#include "sim/snake_system.hpp"

namespace eelab {

const std::vector<RobotType>& robot_types() {
  // One line per robot type: its kind, its name and its system.
  static const std::vector<RobotType> types = {
      {RobotKind::snake, "snake",
       [](const RunSpec& s) -> std::unique_ptr<RobotSystem> { return std::make_unique<SnakeSystem>(s.snake); }},
      {RobotKind::rov, "rov",
       [](const RunSpec& s) -> std::unique_ptr<RobotSystem> { return std::make_unique<RovSystem>(s.rov); }},
  };
  return types;
}

const RobotType& robot_type(RobotKind kind) {
  for (const RobotType& t : robot_types())
    if (t.kind == kind) return t;
  throw std::logic_error("a RobotKind without a registered robot type");
}

const RobotType* find_robot_type(std::string_view name) {
  for (const RobotType& t : robot_types())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace eelab
