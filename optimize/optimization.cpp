#include "optimize/optimization.hpp"

#include <algorithm>
#include <chrono>

#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "api/version.hpp"
#include "optimize/nlopt_search.hpp"
#include "optimize/nsga2_search.hpp"
#include "optimize/pareto.hpp"
#include "optimize/result_fields.hpp"
#include "sweep/engine.hpp"

namespace eelab::optimize {

using nlohmann::json;

namespace {

// The best point again, at the base request's own solver settings (no evaluation tolerance).
json resimulate(const Evaluator& ev, const Evaluation& best) {
  const Problem& p = ev.problem();
  const sweep::Point point = sweep::point_with(0, p.base, ev.settings(best.x));
  json out = {{"x", json::object()}};
  for (std::size_t i = 0; i < p.vary.size(); ++i) out["x"][p.vary[i].path] = best.x[i];
  if (!point.spec) {
    out["request"] = point.invalid_request;
    out["result"] = nullptr;
    out["status"] = "invalid";
    return out;
  }
  const sweep::Row row = sweep::run_point(point, ev.runner(), nullptr);
  out["request"] = api::normalized_request(*point.spec);
  out["request_hash"] = point.hash;
  out["result"] = row.result ? api::result_json(*point.spec, *row.result) : json(nullptr);
  out["status"] = row.status;
  // Its objective and constraint values, and how far they moved from the evaluation's.
  json objectives = json::object();
  for (std::size_t k = 0; k < p.objectives.size(); ++k) {
    const auto v = result_value(out["result"], p.objectives[k].field);
    objectives[p.objectives[k].text()] = v ? json(*v) : json(nullptr);
  }
  out["objectives"] = objectives;
  bool met = row.status == "completed";
  for (const auto& c : p.constraints) {
    const auto v = result_value(out["result"], c.field);
    if (!v || (c.min && *v < *c.min) || (c.max && *v > *c.max)) met = false;
  }
  out["meets_constraints"] = met;
  return out;
}

}  // namespace

json run_optimization(const Problem& problem, const OptimizationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  EvaluatorOptions eo;
  eo.jobs = options.jobs;
  eo.cancel = options.cancel;
  eo.on_progress = options.on_progress;
  eo.on_evaluation = options.on_evaluation;
  eo.runner = options.runner;
  Evaluator ev(problem, eo);
  const bool multi = problem.objectives.size() > 1;
  json out;
  out["optimizer"] = multi ? nsga2_search(ev) : nlopt_search(ev);
  out["optimizer"]["evaluation_rtol"] = problem.evaluation_rtol;
  out["optimizer"]["jobs"] = ev.jobs();

  const std::vector<std::string>& paths = ev.paths();
  const std::vector<std::string>& names = ev.objective_names();
  if (ev.best()) {
    // The best feasible evaluation, re-simulated at the base tolerance; should that run miss a
    // constraint after all, the next best ones (at most kMaxResimulations in all).
    constexpr std::size_t kMaxResimulations = 5;
    std::vector<const Evaluation*> candidates;
    for (const Evaluation* e : ev.evaluations())
      if (e->feasible) candidates.push_back(e);
    std::stable_sort(candidates.begin(), candidates.end(), [&](const Evaluation* a, const Evaluation* b) {
      return ev.signed_objective(*a, 0) < ev.signed_objective(*b, 0);
    });
    json b;
    std::size_t tries = 0;
    for (const Evaluation* c : candidates) {
      if (tries == kMaxResimulations) break;
      ++tries;
      b = resimulate(ev, *c);
      b["evaluation"] = evaluation_json(*c, paths, names, false);
      if (b["meets_constraints"].get<bool>()) break;
    }
    b["resimulations"] = tries;
    out["best"] = b;
  } else {
    out["best"] = nullptr;
  }
  if (multi) {
    std::vector<const Evaluation*> feasible;
    std::vector<std::vector<double>> f;
    for (const Evaluation* e : ev.evaluations())
      if (e->feasible) {
        feasible.push_back(e);
        std::vector<double> row;
        for (std::size_t k = 0; k < problem.objectives.size(); ++k) row.push_back(ev.signed_objective(*e, k));
        f.push_back(row);
      }
    json front = json::array();
    for (std::size_t i : non_dominated(f)) front.push_back(evaluation_json(*feasible[i], paths, names, true));
    out["pareto"] = front;
  }
  json evaluations = json::array(), history = json::array();
  for (const Evaluation* e : ev.evaluations())
    evaluations.push_back(evaluation_json(*e, paths, names, options.evaluation_documents));
  for (const auto& h : ev.history()) history.push_back(h ? json(*h) : json(nullptr));
  out["evaluations"] = evaluations;
  out["history"] = history;
  std::size_t feasible_count = 0, failed = 0;
  for (const Evaluation* e : ev.evaluations()) {
    feasible_count += e->feasible;
    failed += e->status != "completed";
  }
  out["summary"] = {{"evaluations", ev.simulations()},
                    {"max_evaluations", problem.max_evaluations},
                    {"cache_hits", ev.cache_hits()},
                    {"feasible", feasible_count},
                    {"failed", failed},
                    {"cancelled", ev.cancelled()},
                    {"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  out["problem"] = problem_json(problem);
  out["version"] = api::version_json();
  return out;
}

}  // namespace eelab::optimize
