#pragma once
// An optimization problem (issue 16): a base run request, the request fields to vary within a
// box, one objective (or two or more for a Pareto front), constraints on result fields and an
// evaluation budget. `eelab optimize FILE` reads it; docs/optimization.md describes it.
//
//   {"base": {<run request>},
//    "vary": [{"path": "gait.alpha_deg", "min": 10, "max": 60}, ...],   (the sweep's field paths)
//    "objective": "cot",                    or "objectives": ["cot", "-mean_speed_m_s"] ("-" = maximise)
//    "constraints": [{"field": "mean_speed_m_s", "min": 0.3}],
//    "max_evaluations": 300, "seed": 1,
//    "evaluation_rtol": 1e-6,               solver.rtol = atol of the evaluations (the best is
//                                           re-simulated at the base request's own tolerance)
//    "method": {"global": "direct_l", "local": "auto", "global_share": 0.2, "population": 24}}
//   (global: crs2_lm | direct_l | isres | mlsl_lds, NLopt's GN_CRS2_LM, GN_DIRECT_L, GN_ISRES and
//    G_MLSL_LDS with BOBYQA local searches)
//
// Every error is an api::ProblemError (422, /problems/invalid-optimization) listing every bad
// field with its value and limit.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/problem.hpp"

namespace eelab::optimize {

inline constexpr std::size_t kMaxEvaluations = 10'000;  // simulations of one optimization
inline constexpr std::size_t kMaxVary = 16;             // fields varied at once
inline constexpr std::size_t kMaxObjectives = 4;
inline constexpr std::size_t kMaxConstraints = 16;

struct VaryField {
  std::string path;  // as written (a sweep axis path, api/field_path.hpp)
  double min = 0, max = 0;
  bool integer = false;  // an integer request field (snake.links, solver.max_steps): tried as integers
};

struct Objective {
  std::string field;  // a numeric result field (optimize/result_fields.hpp)
  bool maximize = false;
  std::string text() const { return (maximize ? "-" : "") + field; }
};

struct Constraint {
  std::string field;
  std::optional<double> min, max;
};

enum class GlobalMethod { direct_l, crs2_lm, isres, mlsl_lds };
enum class LocalMethod { automatic, cobyla, bobyqa, none };  // automatic: COBYLA with constraints, else BOBYQA
const char* to_string(GlobalMethod m);
const char* to_string(LocalMethod m);

struct MethodSettings {
  // Defaults from the measured comparison in docs/optimization.md: DIRECT-L (deterministic) for
  // 20 % of the budget, then multi-start polishes.
  GlobalMethod global = GlobalMethod::direct_l;
  LocalMethod local = LocalMethod::automatic;
  double global_share = 0.2;    // of max_evaluations for the global phase (single objective)
  std::size_t population = 24;  // NSGA-II population (several objectives), a multiple of 4
};

struct Problem {
  nlohmann::json base = nlohmann::json::object();
  std::vector<VaryField> vary;
  std::vector<Objective> objectives;  // one: single objective; two or more: a Pareto front
  std::vector<Constraint> constraints;
  std::size_t max_evaluations = 300;
  unsigned seed = 1;
  double evaluation_rtol = 1e-6;
  MethodSettings method;
};

// Parses and validates (base a valid run request; every vary path a numeric field of it, bounds
// min < max within the field's own limits; objectives and constraints known result fields;
// budget within kMaxEvaluations). Throws api::ProblemError.
Problem parse_problem(const nlohmann::json& j);
Problem parse_problem_text(const std::string& text);  // malformed JSON: a 400 problem
nlohmann::json problem_json(const Problem& p);        // the problem as read, defaults filled in

api::Problem invalid_optimization(std::vector<api::FieldError> errors);

}  // namespace eelab::optimize
