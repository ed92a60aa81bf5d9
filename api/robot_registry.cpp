#include "api/robot_registry.hpp"

#include <cmath>
#include <stdexcept>

#include "api/field_path.hpp"
#include "sim/robot_registry.hpp"

namespace eelab::api {

using nlohmann::json;

const std::vector<const RobotDescriptor*>& robots() {
  // One line per robot type, in the order of sim/robot_registry.cpp.
  static const std::vector<const RobotDescriptor*> all = {&snake_robot(), &rov_robot()};
  return all;
}

const char* RobotDescriptor::name() const { return robot_type(kind).name; }

const RobotDescriptor& robot(RobotKind kind) {
  for (const RobotDescriptor* d : robots())
    if (d->kind == kind) return *d;
  throw std::logic_error("a RobotKind without a registered robot descriptor");
}

const RobotDescriptor* find_robot(std::string_view name) {
  for (const RobotDescriptor* d : robots())
    if (name == d->name()) return d;
  return nullptr;
}

std::vector<std::string> robot_names() {
  std::vector<std::string> names;
  for (const RobotDescriptor* d : robots()) names.emplace_back(d->name());
  return names;
}

namespace {

json limit_json(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json field_json(const RobotField& f, const json& preset) {
  json j = {{"path", f.path}, {"key", f.key}, {"label", f.label}, {"unit", f.unit}, {"type", f.type}, {"form", f.form}};
  json dflt = nullptr;
  try {
    const auto ptr = field_pointer(f.path);
    if (preset.contains(ptr)) dflt = preset[ptr];
  } catch (const std::exception&) {
  }
  j["default"] = dflt;
  if (f.range) {
    j["minimum"] = limit_json(f.range->lo);
    j["maximum"] = limit_json(f.range->hi);
    j["exclusive_minimum"] = f.range->lo_open;
    j["exclusive_maximum"] = f.range->hi_open;
  }
  if (!f.choices.empty()) {
    json c = json::array();
    for (const auto& [value, label] : f.choices) c.push_back({{"value", value}, {"label", label}});
    j["choices"] = c;
  }
  if (!f.parts.empty()) {
    json p = json::array();
    for (const auto& [label, unit] : f.parts) p.push_back({{"label", label}, {"unit", unit}});
    j["parts"] = p;
    j["legend"] = f.legend;
  }
  if (f.when) j["when"] = {{"path", f.when->first}, {"equals", f.when->second}};
  for (const auto& [name, value] : {std::pair<const char*, const json*>{"symbol", &f.symbol},
                                    {"sweep", &f.sweep},
                                    {"base", &f.base},
                                    {"live", &f.live}})
    if (!value->is_null()) j[name] = *value;
  if (!f.axis.empty()) j["axis"] = f.axis;
  if (f.length_from)
    j["length_from"] = {
        {"path", f.length_from->path}, {"offset", f.length_from->offset}, {"fill", f.length_from->fill}};
  return j;
}

}  // namespace

json sweep_range(double from, double to, int count, bool first) {
  json j = {{"from", from}, {"to", to}, {"count", count}};
  if (first) j["first"] = true;
  return j;
}

json sweep_list(const std::string& values) { return {{"list", values}}; }

json slider(double min, double max, double step, const std::string& id, double blend_s, const std::string& label) {
  json j = {{"min", min}, {"max", max}, {"step", step}, {"id", id}};
  if (blend_s >= 0) j["blend_s"] = blend_s;
  if (!label.empty()) j["label"] = label;
  return j;
}

json robots_json() {
  json list = json::array();
  for (const RobotDescriptor* d : robots()) {
    const json preset = d->preset();
    json fields = json::array();
    for (const RobotField& f : d->fields) fields.push_back(field_json(f, preset));
    json frame_keys = json::array();
    for (const auto& [key, group] : d->frame_keys) frame_keys.push_back({{"key", key}, {"group", group}});
    list.push_back({{"name", d->name()},
                    {"title", d->title},
                    {"sections", d->sections},
                    {"metrics", d->metrics},
                    {"default_metric", d->default_metric},
                    {"default_max_time_s", d->default_max_time_s},
                    {"summary_columns", d->summary_columns},
                    {"frame_keys", frame_keys},
                    {"hello_keys", d->hello_keys},
                    {"fields", fields}});
  }
  return {{"robots", list}};
}

}  // namespace eelab::api
