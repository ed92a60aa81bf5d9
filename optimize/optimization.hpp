#pragma once
// An optimization from problem to output document: the search (NLopt for one objective,
// pagmo's NSGA-II for several), the re-simulation of the best point at the base request's own
// solver tolerance, and the document `eelab optimize` prints (docs/optimization.md):
//   {"best": {"x", "request", "result", "evaluation"}, "pareto": [...] (several objectives),
//    "evaluations": [...], "history": [...], "optimizer": {...}, "problem": {...},
//    "summary": {...}, "version": {...}}
#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>

#include "optimize/evaluator.hpp"
#include "optimize/problem.hpp"

namespace eelab::optimize {

struct OptimizationOptions {
  unsigned jobs = 0;  // 0 = every core
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const Progress&)> on_progress;
  std::function<void(const Evaluation&)> on_evaluation;
  bool evaluation_documents = false;  // put every evaluation's request and result in the output
  sweep::Runner runner;               // how a point runs (default eelab::simulate)
};

nlohmann::json run_optimization(const Problem& problem, const OptimizationOptions& options);

}  // namespace eelab::optimize
