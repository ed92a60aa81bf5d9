#include "sim/robot_registry.hpp"

#include <stdexcept>

#include "sim/rov_system.hpp"
#include "sim/snake_system.hpp"

namespace eelab {

const std::vector<RobotType>& robot_types() {
  // One entry per robot type: its kind, its name, its system and that system's state size.
  static const std::vector<RobotType> types = {
      {RobotKind::snake, "snake",
       [](const RunSpec& s) -> std::unique_ptr<RobotSystem> { return std::make_unique<SnakeSystem>(s.snake); },
       [](const RunSpec& s) { return SnakeModel::state_size_of(s.snake.params.links); }},
      {RobotKind::rov, "rov",
       [](const RunSpec& s) -> std::unique_ptr<RobotSystem> { return std::make_unique<RovSystem>(s.rov); },
       [](const RunSpec&) { return RovModel::kStateSize; }},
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
