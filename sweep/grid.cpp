#include "sweep/grid.hpp"

#include <cstdio>
#include <map>
#include <set>

#include "api/field_path.hpp"
#include "api/json_text.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"

namespace eelab::sweep {

using nlohmann::json;

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string cell_text(const json& value) {
  return value.is_string() ? value.get<std::string>() : api::dump_json_text(value);
}

void check_axes(const std::vector<Axis>& axes) {
  std::map<std::string, std::string> seen;  // JSON pointer → path as written
  for (const Axis& a : axes) {
    const std::string ptr = api::field_pointer(a.path).to_string();
    const auto [it, fresh] = seen.emplace(ptr, a.path);
    if (!fresh)
      sweep_error(a.path, a.path, "two axes set the same field (\"" + it->second + "\" and \"" + a.path + "\")");
    if (a.values.empty()) sweep_error(a.path, json::array(), "an axis needs at least one value");
  }
}

std::size_t grid_size(const std::vector<Axis>& axes) {
  std::size_t n = 1;
  for (const Axis& a : axes) {
    if (a.values.empty()) return 0;
    if (n > kMaxPoints / a.values.size()) n = kMaxPoints + 1;
    else n *= a.values.size();
  }
  if (n > kMaxPoints) {
    std::string sizes;
    for (const Axis& a : axes) sizes += (sizes.empty() ? "" : " x ") + std::to_string(a.values.size());
    sweep_error("axes", sizes, "a sweep has at most " + std::to_string(kMaxPoints) + " points (split it)");
  }
  return n;
}

SweepSpec parse_sweep_spec(const json& j) {
  if (!j.is_object()) sweep_error("", j, "a sweep file is an object {\"base\": {...}, \"axes\": [...]}");
  for (const auto& [key, value] : j.items())
    if (key != "base" && key != "axes") sweep_error(key, value, "unknown sweep key (base, axes)");
  SweepSpec spec;
  if (j.contains("base")) {
    if (!j["base"].is_object()) sweep_error("base", j["base"], "the base run request, a JSON object");
    spec.base = j["base"];
  }
  if (j.contains("axes")) {
    const json& axes = j["axes"];
    if (!axes.is_array()) sweep_error("axes", axes, "an array of axes");
    for (std::size_t i = 0; i < axes.size(); ++i)
      spec.axes.push_back(axis_from_json(axes[i], "axes[" + std::to_string(i) + "]"));
  }
  check_axes(spec.axes);
  grid_size(spec.axes);
  return spec;
}

SweepSpec parse_sweep_spec_text(const std::string& text) { return parse_sweep_spec(api::parse_json_or_problem(text)); }

json sweep_spec_json(const SweepSpec& spec) {
  json axes = json::array();
  for (const Axis& a : spec.axes) axes.push_back(axis_to_json(a));
  return {{"base", spec.base}, {"axes", axes}};
}

Point make_point(std::size_t index, Columns columns, const json& request) {
  Point p;
  p.index = index;
  p.columns = std::move(columns);
  try {
    p.spec = api::parse_run_request(request);
    p.hash = api::request_hash(*p.spec);
  } catch (const api::ProblemError& e) {
    p.problem = e.problem();
    p.invalid_request = request;
    p.hash = fnv1a_hex(api::dump_json_text(request));
  }
  return p;
}

Point point_with(std::size_t index, const json& base, Columns settings, DefaultRequests& defaults) {
  json request = base;
  std::optional<api::FieldError> set_error;
  for (const auto& [path, value] : settings) {
    const std::string robot = request.is_object() && request.contains("robot") && request["robot"].is_string()
                                  ? request["robot"].get<std::string>()
                                  : api::robots().front()->name();  // the default robot
    auto it = defaults.find(robot);
    if (it == defaults.end()) it = defaults.emplace(robot, api::default_request_for(request)).first;
    try {
      api::set_field(request, path, value, it->second);
    } catch (const std::exception& e) {
      if (!set_error) set_error = api::FieldError{path, value, std::string("cannot set this field: ") + e.what()};
    }
  }
  if (!set_error) return make_point(index, std::move(settings), request);
  Point p;
  p.index = index;
  p.columns = std::move(settings);
  p.problem = api::invalid_fields({*set_error});
  p.invalid_request = request;
  p.hash = fnv1a_hex(api::dump_json_text(request));
  return p;
}

Point point_with(std::size_t index, const json& base, Columns settings) {
  DefaultRequests defaults;
  return point_with(index, base, std::move(settings), defaults);
}

std::vector<Point> expand(const SweepSpec& spec) {
  check_axes(spec.axes);
  const std::size_t total = grid_size(spec.axes);
  std::vector<Point> points;
  points.reserve(total);
  DefaultRequests defaults;
  std::vector<std::size_t> digit(spec.axes.size(), 0);
  for (std::size_t index = 0; index < total; ++index) {
    Columns columns;
    columns.reserve(spec.axes.size());
    for (std::size_t k = 0; k < spec.axes.size(); ++k)
      columns.emplace_back(spec.axes[k].path, spec.axes[k].values[digit[k]]);
    points.push_back(point_with(index, spec.base, std::move(columns), defaults));
    // Odometer: the last axis varies fastest.
    for (std::size_t k = spec.axes.size(); k-- > 0;) {
      if (++digit[k] < spec.axes[k].values.size()) break;
      digit[k] = 0;
    }
  }
  return points;
}

void require_valid(const std::vector<Point>& points) {
  struct Seen {
    std::size_t count = 0;
    const Point* first = nullptr;
    api::FieldError error;
  };
  std::map<std::string, Seen> distinct;  // field|value|limit → occurrences
  std::vector<std::string> order;
  std::size_t bad = 0;
  for (const Point& p : points) {
    if (!p.problem) continue;
    ++bad;
    std::vector<api::FieldError> errs = p.problem->errors;
    if (errs.empty()) errs.push_back({"", nullptr, p.problem->detail.empty() ? p.problem->title : p.problem->detail});
    for (const auto& e : errs) {
      const std::string key = e.field + "|" + api::dump_json_text(e.value) + "|" + e.limit;
      auto [it, fresh] = distinct.try_emplace(key);
      if (fresh) {
        it->second.first = &p;
        it->second.error = e;
        order.push_back(key);
      }
      ++it->second.count;
    }
  }
  if (bad == 0) return;
  constexpr std::size_t kMaxListed = 50;
  std::vector<api::FieldError> errors;
  std::string detail = std::to_string(bad) + " of " + std::to_string(points.size()) +
                       (points.size() == 1 ? " grid point is" : " grid points are") + " invalid:";
  for (const std::string& key : order) {
    if (errors.size() == kMaxListed) break;
    const Seen& s = distinct[key];
    std::string at;
    for (const auto& [name, value] : s.first->columns) at += (at.empty() ? "" : ", ") + name + "=" + cell_text(value);
    api::FieldError e = s.error;
    e.limit += " (" + std::to_string(s.count) + (s.count == 1 ? " point" : " points") +
               (at.empty() ? "" : ", first at " + at) + ")";
    detail += " " + e.field + " (" + s.error.limit + ");";
    errors.push_back(std::move(e));
  }
  detail.pop_back();
  throw api::ProblemError(invalid_sweep(std::move(errors), detail));
}

}  // namespace eelab::sweep
