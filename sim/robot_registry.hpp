#pragma once
// The robot types the simulator knows, one entry each: the name used in requests, the stored run
// and the stream, and the factory of its RobotSystem. The JSON side of each robot (its request
// section, result fields, live frames, presets and dashboard fields) is api/robot_registry.hpp,
// keyed by the same RobotKind; this half is what sim/ needs to run a RunSpec.

#include <memory>
#include <string_view>
#include <vector>

#include "sim/robot_system.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

struct RobotType {
  RobotKind kind;
  const char* name;                                                  // "snake", "rov"
  std::unique_ptr<RobotSystem> (*make_system)(const RunSpec& spec);  // from the spec's section of this robot
  int (*state_size)(const RunSpec& spec);  // make_system(spec)->state_size() without building it
};

// Every robot type, in registration order (the first is the default robot of a request).
const std::vector<RobotType>& robot_types();
// The entry of `kind` (every RobotKind has one; checked by tests/sim/robot_registry_test.cpp).
const RobotType& robot_type(RobotKind kind);
// The entry named `name`, or null.
const RobotType* find_robot_type(std::string_view name);

}  // namespace eelab
