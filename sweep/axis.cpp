#include "sweep/axis.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "api/field_path.hpp"
#include "api/json_text.hpp"

namespace eelab::sweep {

using nlohmann::json;

api::Problem invalid_sweep(std::vector<api::FieldError> errors, const std::string& detail) {
  api::Problem p;
  p.type = "/problems/invalid-sweep";
  p.title = "Invalid sweep";
  p.status = 422;
  if (!detail.empty()) {
    p.detail = detail;
  } else {
    std::string d = std::to_string(errors.size()) + (errors.size() == 1 ? " error:" : " errors:");
    for (const auto& e : errors) d += " " + e.field + " (" + e.limit + ");";
    d.pop_back();
    p.detail = d;
  }
  p.errors = std::move(errors);
  return p;
}

void sweep_error(const std::string& field, const json& value, const std::string& limit) {
  throw api::ProblemError(invalid_sweep({{field, value, limit}}));
}

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// Positions of `sep` outside brackets, braces and JSON strings.
std::vector<std::size_t> top_level(const std::string& s, char sep) {
  std::vector<std::size_t> at;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') ++depth;
    else if (c == ']' || c == '}') --depth;
    else if (c == sep && depth == 0) at.push_back(i);
  }
  return at;
}

bool integer_token(const std::string& t) {
  std::size_t i = (!t.empty() && (t[0] == '-' || t[0] == '+')) ? 1 : 0;
  if (i >= t.size()) return false;
  return t.find_first_not_of("0123456789", i) == std::string::npos;
}

// A finite number spelled in full (no trailing text); `what` names it in the error.
double number_token(const std::string& path, const std::string& text, const std::string& token, const char* what) {
  std::string t = trim(token);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    sweep_error(path, text,
                std::string("range ") + what + " \"" + trim(token) +
                    "\" is not a finite number (expected lo:hi:step or lo:hi#count)");
  return v;
}

}  // namespace

double tidy(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return std::strtod(buf, nullptr);
}

std::vector<json> stepped_values(const std::string& path, double lo, double hi, double step, bool integers) {
  const std::string text = json(lo).dump() + ":" + json(hi).dump() + ":" + json(step).dump();
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step))
    sweep_error(path, text, "range bounds and step must be finite numbers");
  if (step == 0) sweep_error(path, text, "range step must not be 0");
  if (lo != hi && (hi - lo) * step < 0)
    sweep_error(path, text, "range step must have the sign of hi - lo (use a negative step to go down)");
  // Number of steps, forgiving rounding (10:90:10 reaches 90, 0:1:0.1 reaches 1).
  const double steps = std::floor((hi - lo) / step + 1e-9);
  if (steps + 1 > static_cast<double>(kMaxAxisValues))
    sweep_error(path, text, "a range gives at most " + std::to_string(kMaxAxisValues) + " values");
  const auto count = static_cast<std::size_t>(steps) + 1;
  std::vector<json> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (integers)
      out.emplace_back(static_cast<long long>(std::llround(lo)) +
                       static_cast<long long>(i) * static_cast<long long>(std::llround(step)));
    else out.emplace_back(tidy(lo + static_cast<double>(i) * step));
  }
  return out;
}

std::vector<json> spaced_values(const std::string& path, double lo, double hi, long long count, bool integers) {
  const std::string text = json(lo).dump() + ":" + json(hi).dump() + "#" + std::to_string(count);
  if (!std::isfinite(lo) || !std::isfinite(hi)) sweep_error(path, text, "range bounds must be finite numbers");
  if (count < 1) sweep_error(path, text, "range count must be at least 1");
  if (count > static_cast<long long>(kMaxAxisValues))
    sweep_error(path, text, "a range gives at most " + std::to_string(kMaxAxisValues) + " values");
  if (count == 1 && lo != hi) sweep_error(path, text, "a count of 1 needs lo == hi (which end did you mean?)");
  std::vector<json> out;
  out.reserve(static_cast<std::size_t>(count));
  if (count == 1) {
    out.emplace_back(integers ? json(static_cast<long long>(std::llround(lo))) : json(lo));
    return out;
  }
  const long long gaps = count - 1;
  // Integers only when every value is one: (hi - lo) divisible by count - 1.
  const bool ints = integers && static_cast<long long>(std::llround(hi - lo)) % gaps == 0;
  for (long long i = 0; i < count; ++i) {
    if (ints) out.emplace_back(std::llround(lo) + i * (std::llround(hi - lo) / gaps));
    else if (i == gaps) out.emplace_back(hi);
    else out.emplace_back(tidy(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(gaps)));
  }
  return out;
}

std::vector<json> parse_axis_values(const std::string& path, const std::string& text_in) {
  const std::string text = trim(text_in);
  if (text.empty()) sweep_error(path, text_in, "an axis needs at least one value");
  const auto commas = top_level(text, ',');
  const auto colons = top_level(text, ':');
  if (commas.empty() && !colons.empty()) {
    // A range: lo:hi:step or lo:hi#count.
    if (colons.size() == 2) {
      const std::string a = text.substr(0, colons[0]), b = text.substr(colons[0] + 1, colons[1] - colons[0] - 1),
                        c = text.substr(colons[1] + 1);
      const double lo = number_token(path, text, a, "start"), hi = number_token(path, text, b, "end"),
                   step = number_token(path, text, c, "step");
      return stepped_values(path, lo, hi, step,
                            integer_token(trim(a)) && integer_token(trim(b)) && integer_token(trim(c)));
    }
    if (colons.size() == 1) {
      const std::string a = text.substr(0, colons[0]), rest = text.substr(colons[0] + 1);
      const auto hash = rest.find('#');
      if (hash == std::string::npos)
        sweep_error(path, text, "a range is lo:hi:step or lo:hi#count (the step or count is missing)");
      const std::string b = rest.substr(0, hash), c = trim(rest.substr(hash + 1));
      const double lo = number_token(path, text, a, "start"), hi = number_token(path, text, b, "end");
      if (!integer_token(c)) sweep_error(path, text, "range count \"" + c + "\" is not an integer");
      long long count = 0;
      const auto [end, ec] = std::from_chars(c.data() + (c[0] == '+'), c.data() + c.size(), count);
      if (ec != std::errc() || end != c.data() + c.size())
        sweep_error(path, text, "range count \"" + c + "\" is out of range");
      return spaced_values(path, lo, hi, count, integer_token(trim(a)) && integer_token(trim(b)));
    }
    sweep_error(path, text, "a range is lo:hi:step or lo:hi#count (too many ':')");
  }
  // A list.
  std::vector<json> out;
  std::size_t start = 0;
  auto add = [&](const std::string& item_in) {
    const std::string item = trim(item_in);
    if (item.empty()) sweep_error(path, text, "empty value in the list (two commas in a row, or a trailing comma?)");
    if (!top_level(item, ':').empty())
      sweep_error(path, text,
                  "list item \"" + item +
                      "\" looks like a range; a range cannot be part of a list "
                      "(quote a string that contains ':' as JSON, \"a:b\")");
    out.push_back(api::parse_value(item));
  };
  for (const std::size_t c : commas) {
    add(text.substr(start, c - start));
    start = c + 1;
  }
  add(text.substr(start));
  if (out.size() > kMaxAxisValues)
    sweep_error(path, text, "an axis has at most " + std::to_string(kMaxAxisValues) + " values");
  return out;
}

namespace {
void check_path(const std::string& path, const std::string& where) {
  try {
    api::field_pointer(path);
  } catch (const std::invalid_argument& e) {
    sweep_error(where, path, e.what());
  }
}
}  // namespace

Axis parse_axis(const std::string& text) {
  // Axis text comes from the command line: invalid UTF-8 would reach every document it fills.
  if (!api::is_valid_utf8(text)) sweep_error("axis", api::to_valid_utf8(text), "an axis must be UTF-8 text");
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    sweep_error("axis", text, "an axis is PATH=VALUES, e.g. links=5,10,20 or gait.alpha_deg=10:90:10");
  Axis axis;
  axis.path = trim(text.substr(0, eq));
  check_path(axis.path, axis.path);
  axis.values = parse_axis_values(axis.path, text.substr(eq + 1));
  return axis;
}

Axis axis_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) sweep_error(where, j, "an axis is an object {\"path\": ..., \"values\" or \"range\": ...}");
  for (const auto& [key, value] : j.items())
    if (key != "path" && key != "values" && key != "range")
      sweep_error(where + "." + key, value, "unknown axis key (path, values, range)");
  if (!j.contains("path") || !j["path"].is_string() || j["path"].get<std::string>().empty())
    sweep_error(where + ".path", j.value("path", json()), "a non-empty string, the dotted field path");
  Axis axis;
  axis.path = j["path"].get<std::string>();
  check_path(axis.path, where + ".path");
  const bool has_values = j.contains("values"), has_range = j.contains("range");
  if (has_values == has_range) sweep_error(where, j, "exactly one of \"values\" and \"range\"");
  if (has_values) {
    const json& v = j["values"];
    if (v.is_string()) {
      axis.values = parse_axis_values(axis.path, v.get<std::string>());
    } else if (v.is_array()) {
      if (v.empty()) sweep_error(where + ".values", v, "an axis needs at least one value");
      if (v.size() > kMaxAxisValues)
        sweep_error(where + ".values", v.size(), "an axis has at most " + std::to_string(kMaxAxisValues) + " values");
      axis.values.assign(v.begin(), v.end());
    } else {
      sweep_error(where + ".values", v, "an array of values or a string in the command-line syntax");
    }
    return axis;
  }
  const json& r = j["range"];
  if (!r.is_object()) sweep_error(where + ".range", r, "an object {\"from\", \"to\", \"step\" or \"count\"}");
  for (const auto& [key, value] : r.items())
    if (key != "from" && key != "to" && key != "step" && key != "count")
      sweep_error(where + ".range." + key, value, "unknown range key (from, to, step, count)");
  for (const char* key : {"from", "to"})
    if (!r.contains(key) || !r[key].is_number()) sweep_error(where + ".range." + key, r.value(key, json()), "a number");
  const bool has_step = r.contains("step"), has_count = r.contains("count");
  if (has_step == has_count) sweep_error(where + ".range", r, "exactly one of \"step\" and \"count\"");
  const double lo = r["from"].get<double>(), hi = r["to"].get<double>();
  const bool ints = r["from"].is_number_integer() && r["to"].is_number_integer();
  if (has_step) {
    if (!r["step"].is_number()) sweep_error(where + ".range.step", r["step"], "a number");
    axis.values = stepped_values(axis.path, lo, hi, r["step"].get<double>(), ints && r["step"].is_number_integer());
  } else {
    if (!r["count"].is_number_integer()) sweep_error(where + ".range.count", r["count"], "an integer >= 1");
    axis.values = spaced_values(axis.path, lo, hi, r["count"].get<long long>(), ints);
  }
  return axis;
}

json axis_to_json(const Axis& axis) { return {{"path", axis.path}, {"values", axis.values}}; }

}  // namespace eelab::sweep
