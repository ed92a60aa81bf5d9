#pragma once
// Runs the points an optimizer asks for: each point is the base request with the vary fields set
// (sweep::point_with, the sweep's own path resolution), evaluated in batches in parallel on the
// sweep engine (sweep::run_sweep), cached by request hash (a point asked for twice runs once),
// and recorded in evaluation order with the best feasible objective so far.
//
// Points are given in the unit cube u in [0, 1]^n: x = min + u (max - min), integer fields
// rounded to the nearest integer. The evaluations run at the problem's evaluation tolerance
// (solver.rtol = solver.atol = evaluation_rtol). A batch never runs more simulations than the
// budget has left: points past the budget come back as nullptr.

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "optimize/evaluation.hpp"
#include "optimize/problem.hpp"
#include "sweep/engine.hpp"
#include "sweep/grid.hpp"

namespace eelab::optimize {

struct Progress {
  std::size_t evaluations = 0;  // simulations run
  std::size_t budget = 0;       // max_evaluations
  std::size_t cache_hits = 0;
  std::optional<double> best;  // best feasible value of the first objective (as in the result)
  double elapsed_s = 0;
  std::optional<double> eta_s;  // (budget - evaluations) at the rate so far
};

struct EvaluatorOptions {
  unsigned jobs = 0;  // sweep engine threads; 0 = every core
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const Progress&)> on_progress;  // after every batch, on the calling thread
  // Every new evaluation, in order (the server stores it as a run), on the calling thread.
  std::function<void(const Evaluation&)> on_evaluation;
  sweep::Runner runner;  // how a point runs (default eelab::simulate; the server holds a CPU slot)
};

class Evaluator {
 public:
  Evaluator(const Problem& problem, EvaluatorOptions options);

  // Evaluates the points (unit-cube coordinates) and returns their evaluations in the same order
  // (cached ones included); nullptr for a point past the budget or after cancellation.
  std::vector<const Evaluation*> evaluate(const std::vector<std::vector<double>>& unit_points);

  // The request values of a unit-cube point (integers rounded, clamped to the box).
  std::vector<double> values(const std::vector<double>& unit_point) const;
  // The unit-cube point of request values.
  std::vector<double> unit(const std::vector<double>& values) const;
  // (path, value) settings of the vary fields, integers as JSON integers.
  sweep::Columns settings(const std::vector<double>& values) const;

  // The bound the search holds constraint c to: the stated bound tightened by a relative margin
  // of 1000 * evaluation_rtol (clipped to 1e-6..1e-2; 1e-3 at the default 1e-6, five times the
  // measured tolerance error of docs/optimization.md), so that the best point still meets the
  // stated bound when it is re-simulated at the base request's tolerance.
  double search_bound(const Constraint& c, bool is_min) const;
  double constraint_margin() const;

  // Minimised value of objective k: the field's value, negated for a maximised objective.
  double signed_objective(const Evaluation& e, std::size_t k) const;

  const std::vector<const Evaluation*>& evaluations() const { return order_; }  // in order
  // Best feasible value of the first objective so far, per evaluation (null before the first).
  const std::vector<std::optional<double>>& history() const { return history_; }
  const Evaluation* best() const { return best_; }  // best feasible (first objective), or nullptr
  std::size_t simulations() const { return order_.size(); }
  std::size_t cache_hits() const { return cache_hits_; }
  std::size_t remaining() const;
  bool cancelled() const { return options_.cancel && options_.cancel->load(); }
  const Problem& problem() const { return problem_; }
  const std::vector<std::string>& paths() const { return paths_; }
  const std::vector<std::string>& objective_names() const { return objective_names_; }
  unsigned jobs() const { return jobs_; }
  const sweep::Runner& runner() const { return options_.runner; }

 private:
  Evaluation record(const sweep::Row& row, const std::vector<double>& x, const sweep::Point& point) const;
  void report_progress() const;

  const Problem& problem_;
  EvaluatorOptions options_;
  unsigned jobs_;
  std::vector<std::string> paths_, objective_names_;
  sweep::DefaultRequests defaults_;
  std::deque<Evaluation> store_;  // stable addresses
  std::vector<const Evaluation*> order_;
  std::unordered_map<std::string, const Evaluation*> by_hash_;
  std::vector<std::optional<double>> history_;
  const Evaluation* best_ = nullptr;
  std::size_t cache_hits_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace eelab::optimize
