#pragma once
// Degrees <-> radians. Requests and results speak degrees (api/, sim/run_spec); the models
// compute in radians.
#include <numbers>

namespace eelab {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;  // multiply degrees by it
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  // multiply radians by it

}  // namespace eelab
