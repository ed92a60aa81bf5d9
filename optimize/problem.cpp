#include "optimize/problem.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "api/field_path.hpp"
#include "api/json_text.hpp"
#include "api/robot_registry.hpp"
#include "api/run_request_json.hpp"
#include "optimize/result_fields.hpp"
#include "sweep/grid.hpp"

namespace eelab::optimize {

using nlohmann::json;

const char* to_string(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::direct_l: return "direct_l";
    case GlobalMethod::crs2_lm: return "crs2_lm";
    case GlobalMethod::isres: return "isres";
    case GlobalMethod::mlsl_lds: return "mlsl_lds";
  }
  return "crs2_lm";
}

const char* to_string(LocalMethod m) {
  switch (m) {
    case LocalMethod::automatic: return "auto";
    case LocalMethod::cobyla: return "cobyla";
    case LocalMethod::bobyqa: return "bobyqa";
    case LocalMethod::none: return "none";
  }
  return "auto";
}

api::Problem invalid_optimization(std::vector<api::FieldError> errors) {
  api::Problem p;
  p.type = "/problems/invalid-optimization";
  p.title = "Invalid optimization";
  p.status = 422;
  std::string d = std::to_string(errors.size()) + (errors.size() == 1 ? " error:" : " errors:");
  for (const auto& e : errors) d += " " + e.field + " (" + e.limit + ");";
  d.pop_back();
  p.detail = d;
  p.errors = std::move(errors);
  return p;
}

namespace {

class Errors {
 public:
  void add(std::string field, json value, std::string limit) {
    list.push_back({std::move(field), std::move(value), std::move(limit)});
  }
  std::vector<api::FieldError> list;
};

std::string fields_text() {
  std::string t;
  for (const auto& f : result_fields()) t += (t.empty() ? "" : ", ") + f;
  return t;
}

std::optional<Objective> read_objective(const json& v, const std::string& where, bool has_mission, Errors& errors) {
  if (!v.is_string() || v.get<std::string>().empty()) {
    errors.add(where, v, "a result field name, \"-\" in front to maximise (" + fields_text() + ")");
    return std::nullopt;
  }
  std::string s = v.get<std::string>();
  Objective o;
  if (s[0] == '-' || s[0] == '+') {
    o.maximize = s[0] == '-';
    s.erase(0, 1);
  }
  o.field = s;
  if (!is_result_field(s)) {
    errors.add(where, v, "an unknown result field; one of " + fields_text() + " (\"-\" in front to maximise)");
    return std::nullopt;
  }
  if (needs_mission(s) && !has_mission) {
    errors.add(where, v, "an endurance field needs a \"mission\" section in base (docs/mission.md)");
    return std::nullopt;
  }
  return o;
}

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

// The error of `point` (a base with one field set) reported against vary[i].min or .max.
void bound_errors(const sweep::Point& point, const std::string& path, const std::string& where, const json& value,
                  Errors& errors) {
  if (!point.problem) return;
  const std::string ptr = api::field_pointer(path).to_string();
  bool named = false;
  for (const auto& e : point.problem->errors) {
    std::string eptr;
    try {
      eptr = api::field_pointer(e.field).to_string();
    } catch (const std::invalid_argument&) {
    }
    if (eptr == ptr) {
      errors.add(where, value, "outside the field's limits: " + e.limit);
      named = true;
    }
  }
  if (!named) {
    std::string why;
    for (const auto& e : point.problem->errors) why += (why.empty() ? "" : "; ") + e.field + " (" + e.limit + ")";
    if (why.empty()) why = point.problem->detail;
    errors.add(where, value, "the base request with " + path + " = " + value.dump() + " is invalid: " + why);
  }
}

void read_vary(const json& vary, const json& base, const json& normalized, Problem& p, Errors& errors) {
  if (!vary.is_array() || vary.empty() || vary.size() > kMaxVary) {
    errors.add("vary", vary, "an array of 1 to " + std::to_string(kMaxVary) + " fields {\"path\", \"min\", \"max\"}");
    return;
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < vary.size(); ++i) {
    const std::string where = "vary[" + std::to_string(i) + "]";
    const json& v = vary[i];
    if (!v.is_object()) {
      errors.add(where, v, "an object {\"path\", \"min\", \"max\"}");
      continue;
    }
    for (const auto& [key, value] : v.items())
      if (key != "path" && key != "min" && key != "max")
        errors.add(where + "." + key, value, "unknown key (path, min, max)");
    VaryField f;
    bool ok = true;
    if (!v.contains("path") || !v["path"].is_string() || v["path"].get<std::string>().empty()) {
      errors.add(where + ".path", v.value("path", json()),
                 "a non-empty string, a request field path such as gait.alpha_deg");
      ok = false;
    } else {
      f.path = v["path"].get<std::string>();
      try {
        const auto ptr = api::field_pointer(f.path);
        if (!seen.insert(ptr.to_string()).second) {
          errors.add(where + ".path", f.path, "this field is already varied");
          ok = false;
        } else if (!normalized.contains(ptr) || !normalized[ptr].is_number()) {
          errors.add(where + ".path", f.path,
                     normalized.contains(ptr)
                         ? "not a numeric field of the request"
                         : "an unknown field for this base request (robot \"" +
                               normalized.value("robot", std::string(api::robots().front()->name())) + "\")");
          ok = false;
        } else {
          f.integer = normalized[ptr].is_number_integer();
        }
      } catch (const std::invalid_argument& e) {
        errors.add(where + ".path", f.path, e.what());
        ok = false;
      }
    }
    for (const char* key : {"min", "max"})
      if (!v.contains(key) || !finite_number(v[key])) {
        errors.add(where + "." + key, v.value(key, json()), "a finite number");
        ok = false;
      }
    const bool bounds = finite_number(v.value("min", json())) && finite_number(v.value("max", json()));
    if (bounds && !(v["min"].get<double>() < v["max"].get<double>())) {
      errors.add(where + ".min", v["min"], "min < max (max is " + v["max"].dump() + ")");
      continue;
    }
    if (!ok) continue;
    f.min = v["min"].get<double>();
    f.max = v["max"].get<double>();
    if (f.integer) {
      bool ints = true;
      for (const char* key : {"min", "max"})
        if (v[key].get<double>() != std::floor(v[key].get<double>())) {
          errors.add(where + "." + key, v[key], "an integer (" + f.path + " is an integer field)");
          ints = false;
        }
      if (!ints) continue;
    }
    auto value_json = [&](double x) { return f.integer ? json(static_cast<long long>(x)) : json(x); };
    for (const auto& [key, x] : {std::pair<const char*, double>{"min", f.min}, {"max", f.max}}) {
      const sweep::Point point = sweep::point_with(0, base, {{f.path, value_json(x)}});
      bound_errors(point, f.path, where + "." + key, v[key], errors);
    }
    p.vary.push_back(f);
  }
}

}  // namespace

Problem parse_problem(const json& j) {
  Errors errors;
  if (!j.is_object())
    throw api::ProblemError(invalid_optimization(
        {{"", j, "an optimization problem is a JSON object {\"base\", \"vary\", \"objective\", ...}"}}));
  static const std::set<std::string> keys = {
      "base", "vary", "objective", "objectives", "constraints", "max_evaluations", "seed", "evaluation_rtol", "method"};
  for (const auto& [key, value] : j.items())
    if (!keys.count(key))
      errors.add(key, value,
                 "unknown key (base, vary, objective, objectives, constraints, max_evaluations, seed, evaluation_rtol, "
                 "method)");
  Problem p;

  // The base request must itself be valid: its errors are listed under "base.".
  json normalized;
  bool base_ok = false;
  if (j.contains("base")) {
    if (!j["base"].is_object()) errors.add("base", j["base"], "the base run request, a JSON object");
    else p.base = j["base"];
  }
  try {
    normalized = api::normalized_request(api::parse_run_request(p.base));
    base_ok = true;
  } catch (const api::ProblemError& e) {
    for (const auto& fe : e.problem().errors)
      errors.add(fe.field.empty() ? "base" : "base." + fe.field, fe.value, fe.limit);
  }
  const bool has_mission = base_ok && normalized.contains("mission");

  if (!j.contains("vary"))
    errors.add("vary", nullptr, "required: the fields to vary, [{\"path\", \"min\", \"max\"}, ...]");
  else if (base_ok) read_vary(j["vary"], p.base, normalized, p, errors);

  const bool one = j.contains("objective"), many = j.contains("objectives");
  if (one == many) {
    errors.add(one ? "objectives" : "objective", one ? j["objectives"] : json(nullptr),
               "exactly one of \"objective\" (a result field) and \"objectives\" (two or more, a Pareto front)");
  } else if (one) {
    if (auto o = read_objective(j["objective"], "objective", has_mission, errors)) p.objectives.push_back(*o);
  } else {
    const json& os = j["objectives"];
    if (!os.is_array() || os.size() < 2 || os.size() > kMaxObjectives) {
      errors.add("objectives", os,
                 "an array of 2 to " + std::to_string(kMaxObjectives) + " result fields (one: use \"objective\")");
    } else {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < os.size(); ++i) {
        const std::string where = "objectives[" + std::to_string(i) + "]";
        if (auto o = read_objective(os[i], where, has_mission, errors)) {
          if (!seen.insert(o->field).second) errors.add(where, os[i], "this field is already an objective");
          else p.objectives.push_back(*o);
        }
      }
    }
  }

  if (j.contains("constraints")) {
    const json& cs = j["constraints"];
    if (!cs.is_array() || cs.size() > kMaxConstraints) {
      errors.add("constraints", cs,
                 "an array of at most " + std::to_string(kMaxConstraints) + " {\"field\", \"min\" and/or \"max\"}");
    } else {
      for (std::size_t i = 0; i < cs.size(); ++i) {
        const std::string where = "constraints[" + std::to_string(i) + "]";
        const json& c = cs[i];
        if (!c.is_object()) {
          errors.add(where, c, "an object {\"field\", \"min\" and/or \"max\"}");
          continue;
        }
        for (const auto& [key, value] : c.items())
          if (key != "field" && key != "min" && key != "max")
            errors.add(where + "." + key, value, "unknown key (field, min, max)");
        Constraint k;
        bool ok = true;
        const json field = c.value("field", json());
        if (!field.is_string() || !is_result_field(field.get<std::string>())) {
          errors.add(where + ".field", field, "a result field; one of " + fields_text());
          ok = false;
        } else if (needs_mission(field.get<std::string>()) && !has_mission) {
          errors.add(where + ".field", field,
                     "an endurance field needs a \"mission\" section in base (docs/mission.md)");
          ok = false;
        } else {
          k.field = field.get<std::string>();
        }
        for (const char* key : {"min", "max"}) {
          if (!c.contains(key)) continue;
          if (!finite_number(c[key])) {
            errors.add(where + "." + key, c[key], "a finite number");
            ok = false;
          } else {
            (std::string(key) == "min" ? k.min : k.max) = c[key].get<double>();
          }
        }
        if (!c.contains("min") && !c.contains("max")) {
          errors.add(where, c, "a constraint needs \"min\", \"max\" or both");
          ok = false;
        }
        if (k.min && k.max && !(*k.min < *k.max)) {
          errors.add(where + ".min", c["min"], "min < max (max is " + c["max"].dump() + ")");
          ok = false;
        }
        if (ok) p.constraints.push_back(k);
      }
    }
  }

  if (j.contains("method")) {
    const json& m = j["method"];
    if (!m.is_object()) {
      errors.add("method", m, "an object {\"global\", \"local\", \"global_share\", \"population\"}");
    } else {
      for (const auto& [key, value] : m.items()) {
        if (key == "global") {
          const std::string s = value.is_string() ? value.get<std::string>() : "";
          if (s == "direct_l") p.method.global = GlobalMethod::direct_l;
          else if (s == "crs2_lm") p.method.global = GlobalMethod::crs2_lm;
          else if (s == "isres") p.method.global = GlobalMethod::isres;
          else if (s == "mlsl_lds") p.method.global = GlobalMethod::mlsl_lds;
          else
            errors.add("method.global", value,
                       "one of \"direct_l\", \"crs2_lm\", \"isres\", \"mlsl_lds\" (NLopt's GN_DIRECT_L, GN_CRS2_LM, "
                       "GN_ISRES, G_MLSL_LDS)");
        } else if (key == "local") {
          const std::string s = value.is_string() ? value.get<std::string>() : "";
          if (s == "auto") p.method.local = LocalMethod::automatic;
          else if (s == "cobyla") p.method.local = LocalMethod::cobyla;
          else if (s == "bobyqa") p.method.local = LocalMethod::bobyqa;
          else if (s == "none") p.method.local = LocalMethod::none;
          else errors.add("method.local", value, "one of \"auto\", \"cobyla\", \"bobyqa\", \"none\"");
        } else if (key == "global_share") {
          if (!finite_number(value) || !(value.get<double>() > 0) || value.get<double>() > 1)
            errors.add("method.global_share", value, "0 < global_share <= 1");
          else p.method.global_share = value.get<double>();
        } else if (key == "population") {
          if (!value.is_number_integer() || value.get<long long>() < 8 || value.get<long long>() > 1000 ||
              value.get<long long>() % 4 != 0)
            errors.add("method.population", value, "8 <= population <= 1000, a multiple of 4 (NSGA-II)");
          else p.method.population = value.get<std::size_t>();
        } else {
          errors.add("method." + key, value, "unknown key (global, local, global_share, population)");
        }
      }
    }
  }

  if (j.contains("max_evaluations")) {
    const json& v = j["max_evaluations"];
    if (!v.is_number_integer() || v.get<long long>() < 10 ||
        v.get<long long>() > static_cast<long long>(kMaxEvaluations))
      errors.add("max_evaluations", v, "10 <= max_evaluations <= " + std::to_string(kMaxEvaluations) + ", an integer");
    else p.max_evaluations = v.get<std::size_t>();
  }
  if (p.objectives.size() > 1 && p.max_evaluations < 2 * p.method.population)
    errors.add("max_evaluations", p.max_evaluations,
               "at least 2 * method.population = " + std::to_string(2 * p.method.population) + " for a Pareto front");
  if (j.contains("seed")) {
    const json& v = j["seed"];
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 4294967295LL)
      errors.add("seed", v, "0 <= seed <= 4294967295, an integer");
    else p.seed = static_cast<unsigned>(v.get<long long>());
  }
  if (j.contains("evaluation_rtol")) {
    const json& v = j["evaluation_rtol"];
    if (!finite_number(v) || v.get<double>() < 1e-14 || v.get<double>() >= 1)
      errors.add("evaluation_rtol", v, "1e-14 <= evaluation_rtol < 1 (solver.rtol and atol of the evaluations)");
    else p.evaluation_rtol = v.get<double>();
  }
  if (!errors.list.empty()) throw api::ProblemError(invalid_optimization(std::move(errors.list)));
  return p;
}

Problem parse_problem_text(const std::string& text) { return parse_problem(api::parse_json_or_problem(text)); }

json problem_json(const Problem& p) {
  json vary = json::array();
  for (const auto& v : p.vary)
    vary.push_back({{"path", v.path},
                    {"min", v.integer ? json(static_cast<long long>(v.min)) : json(v.min)},
                    {"max", v.integer ? json(static_cast<long long>(v.max)) : json(v.max)}});
  json constraints = json::array();
  for (const auto& c : p.constraints) {
    json cj = {{"field", c.field}};
    if (c.min) cj["min"] = *c.min;
    if (c.max) cj["max"] = *c.max;
    constraints.push_back(cj);
  }
  json j = {{"base", p.base},
            {"vary", vary},
            {"constraints", constraints},
            {"max_evaluations", p.max_evaluations},
            {"seed", p.seed},
            {"evaluation_rtol", p.evaluation_rtol},
            {"method",
             {{"global", to_string(p.method.global)},
              {"local", to_string(p.method.local)},
              {"global_share", p.method.global_share},
              {"population", p.method.population}}}};
  if (p.objectives.size() == 1) {
    j["objective"] = p.objectives[0].text();
  } else {
    json os = json::array();
    for (const auto& o : p.objectives) os.push_back(o.text());
    j["objectives"] = os;
  }
  return j;
}

}  // namespace eelab::optimize
