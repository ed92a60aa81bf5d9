#pragma once
// What many tests start with: degrees to radians and numbers for RecordProperty (shown in the
// XML report) in scientific notation.
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>

namespace eelab::test {

// 1 degree in radians, computed here (not models/angles.hpp) so tests check the code against it.
inline constexpr double kDeg = std::numbers::pi / 180.0;

// v in scientific notation with `digits` digits after the point (4: "1.2346e-05").
inline std::string sci(double v, int digits = 4) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace eelab::test
