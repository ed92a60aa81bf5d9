#include "db/run_query.hpp"

#include <charconv>
#include <cmath>
#include <map>

#include "db/errors.hpp"
#include "db/internal/query_plan.hpp"

namespace eelab::db {

const std::vector<std::string>& sortable_fields() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : detail::fields())
      if (f.sortable) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

const std::vector<std::string>& range_fields() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : detail::fields())
      if (f.range) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

namespace {

double parse_double(const std::string& name, const std::string& text) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    throw QueryError(name, text, "a finite number");
  return v;
}

template <class Int>
Int parse_int(const std::string& name, const std::string& text, Int lo, Int hi) {
  Int v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi)
    throw QueryError(name, text, "an integer, " + std::to_string(lo) + " <= " + name + " <= " + std::to_string(hi));
  return v;
}

}  // namespace

RunQuery parse_run_query(const std::vector<std::pair<std::string, std::string>>& params) {
  RunQuery q;
  std::map<std::string, std::string> seen;
  std::map<std::string, RangeFilter> ranges;
  for (const auto& [name, value] : params) {
    if (!seen.emplace(name, value).second) throw QueryError(name, value, "given at most once");
    if (name == "robot") q.robot = value;
    else if (name == "status") q.status = value;
    else if (name == "links") q.links = parse_int<std::int64_t>(name, value, 0, 1'000'000);
    else if (name == "pattern") {
      if (value != "lateral" && value != "eel" && value != "custom")
        throw QueryError(name, value, "one of \"lateral\" \"eel\" \"custom\"");
      q.pattern = value;
    } else if (name == "solver_method") {
      if (value != "bdf" && value != "adams" && value != "rk45" && value != "radau")
        throw QueryError(name, value, "one of \"bdf\" \"adams\" \"rk45\" \"radau\"");
      q.solver_method = value;
    } else if (name == "sweep_id") q.sweep_id = value;
    else if (name == "tag") q.tag = value;
    else if (name == "q") q.text = value;
    else if (name == "created_after") q.created_after = value;
    else if (name == "created_before") q.created_before = value;
    else if (name == "sort") q.sort = value;
    else if (name == "limit") q.limit = parse_int<std::size_t>(name, value, 1, kMaxListLimit);
    else if (name == "cursor") q.cursor = value;
    else if (name == "include") {
      if (value != "documents") throw QueryError(name, value, "\"documents\"");
      q.include_documents = true;
    } else {
      const bool is_min = name.ends_with("_min"), is_max = name.ends_with("_max");
      const std::string field = (is_min || is_max) ? name.substr(0, name.size() - 4) : std::string();
      const auto* f = detail::find_field(field);
      if (!f || !f->range)
        throw QueryError(name, value,
                         "a known parameter: robot, status, links, pattern, solver_method, sweep_id, tag, q, "
                         "created_after, created_before, sort, limit, cursor, include, or <field>_min/<field>_max");
      auto& r = ranges[field];
      r.field = field;
      (is_min ? r.min : r.max) = parse_double(name, value);
    }
  }
  for (auto& [_, r] : ranges) q.ranges.push_back(r);
  detail::plan_list(q);  // validates everything else now, with the same errors as list_runs
  return q;
}

}  // namespace eelab::db
