#pragma once
// Sweep axes: a dotted field path of the run request (api/field_path.hpp) and the values it
// takes. The command line writes an axis as PATH=VALUES, a sweep file as a JSON object.
//
//   list   links=5,10,20      gait.pattern=lateral,eel      thrust.tau=[1,0,0,0,0,0],[2,0,0,0,0,0]
//          (each item is JSON if it parses as JSON, else a string; commas inside [], {} or ""
//          do not split)
//   range  gait.alpha_deg=10:90:10     lo:hi:step, the values lo, lo+step, ... not beyond hi
//          gait.alpha_deg=20:30#5      lo:hi#count, count evenly spaced values, both ends included
//
// A range whose bounds and step are integers (and, for #count, whose values all are) gives
// integers, so links=5:20:5 is valid for the integer field snake.links.
// Every error is an api::ProblemError naming the axis.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/problem.hpp"

namespace eelab::sweep {

inline constexpr std::size_t kMaxAxisValues = 100'000;  // values of one axis
inline constexpr std::size_t kMaxPoints = 100'000;      // points of one grid (Cartesian product)

struct Axis {
  std::string path;
  std::vector<nlohmann::json> values;
};

// "PATH=VALUES" as above.
Axis parse_axis(const std::string& text);
// The VALUES part for the axis `path`.
std::vector<nlohmann::json> parse_axis_values(const std::string& path, const std::string& text);

// Evenly stepped values lo, lo+step, ... (not beyond hi); `integers` makes them JSON integers.
std::vector<nlohmann::json> stepped_values(const std::string& path, double lo, double hi, double step, bool integers);
// `count` evenly spaced values from lo to hi, both included.
std::vector<nlohmann::json> spaced_values(const std::string& path, double lo, double hi, long long count,
                                          bool integers);

// v rounded to 15 significant digits: drops the last bits of a computed grid value (0.1 + 2*0.1
// gives 0.3, not 0.30000000000000004; 360/19 gives 18.9473684210526) while every value written
// with at most 15 significant digits (all a double holds exactly in decimal) comes back unchanged.
double tidy(double v);

// A sweep-file axis: {"path": P, "values": [v, ...]}, {"path": P, "values": "10:90:10"} (the
// command-line syntax), {"path": P, "range": {"from": a, "to": b, "step": s}} or
// {"path": P, "range": {"from": a, "to": b, "count": k}}. `where` names it in errors ("axes[1]").
Axis axis_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json axis_to_json(const Axis& axis);  // {"path": P, "values": [...]}

// The problem document of an invalid sweep (422, type /problems/invalid-sweep).
api::Problem invalid_sweep(std::vector<api::FieldError> errors, const std::string& detail = "");
// Throws ProblemError(invalid_sweep({{field, value, limit}})).
[[noreturn]] void sweep_error(const std::string& field, const nlohmann::json& value, const std::string& limit);

}  // namespace eelab::sweep
