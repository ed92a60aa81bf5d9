#include "optimize/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "optimize/result_fields.hpp"
#include "sweep/engine.hpp"

namespace eelab::optimize {

using nlohmann::json;

Evaluator::Evaluator(const Problem& problem, EvaluatorOptions options)
    : problem_(problem), options_(std::move(options)), start_(std::chrono::steady_clock::now()) {
  jobs_ = options_.jobs ? options_.jobs : std::max(1u, std::thread::hardware_concurrency());
  for (const auto& v : problem_.vary) paths_.push_back(v.path);
  for (const auto& o : problem_.objectives) objective_names_.push_back(o.text());
}

std::vector<double> Evaluator::values(const std::vector<double>& u) const {
  std::vector<double> x(problem_.vary.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const VaryField& f = problem_.vary[i];
    const double t = std::clamp(i < u.size() && std::isfinite(u[i]) ? u[i] : 0.5, 0.0, 1.0);
    double v = f.min + t * (f.max - f.min);
    if (f.integer) v = std::round(v);
    x[i] = std::clamp(v, f.min, f.max);
  }
  return x;
}

std::vector<double> Evaluator::unit(const std::vector<double>& x) const {
  std::vector<double> u(problem_.vary.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const VaryField& f = problem_.vary[i];
    u[i] = std::clamp((x[i] - f.min) / (f.max - f.min), 0.0, 1.0);
  }
  return u;
}

sweep::Columns Evaluator::settings(const std::vector<double>& x) const {
  sweep::Columns c;
  for (std::size_t i = 0; i < problem_.vary.size(); ++i)
    c.emplace_back(problem_.vary[i].path,
                   problem_.vary[i].integer ? json(static_cast<long long>(std::llround(x[i]))) : json(x[i]));
  return c;
}

double Evaluator::signed_objective(const Evaluation& e, std::size_t k) const {
  if (k >= e.objectives.size() || !e.objectives[k]) return std::numeric_limits<double>::infinity();
  return problem_.objectives[k].maximize ? -*e.objectives[k] : *e.objectives[k];
}

double Evaluator::constraint_margin() const { return std::clamp(1000.0 * problem_.evaluation_rtol, 1e-6, 1e-2); }

double Evaluator::search_bound(const Constraint& c, bool is_min) const {
  const double b = is_min ? *c.min : *c.max;
  const double shift = constraint_margin() * std::max(std::abs(b), 1e-9);
  return is_min ? b + shift : b - shift;
}

std::size_t Evaluator::remaining() const {
  return problem_.max_evaluations > order_.size() ? problem_.max_evaluations - order_.size() : 0;
}

Evaluation Evaluator::record(const sweep::Row& row, const std::vector<double>& x, const sweep::Point& point) const {
  Evaluation e;
  e.index = order_.size();
  e.x = x;
  e.request_hash = point.hash;
  e.status = row.status;
  e.message = row.message;
  if (point.spec) e.request = api::normalized_request(*point.spec);
  if (point.spec && row.result) e.result = api::result_json(*point.spec, *row.result);
  for (const auto& o : problem_.objectives) e.objectives.push_back(result_value(e.result, o.field));
  for (const auto& c : problem_.constraints) {
    const auto v = result_value(e.result, c.field);
    e.constraints.push_back(v);
    if (!v) {
      e.violation += 1;
      continue;
    }
    if (c.min && *v < search_bound(c, true))
      e.violation += (search_bound(c, true) - *v) / std::max(std::abs(*c.min), 1e-9);
    if (c.max && *v > search_bound(c, false))
      e.violation += (*v - search_bound(c, false)) / std::max(std::abs(*c.max), 1e-9);
  }
  e.feasible = e.status == "completed" && e.violation == 0 &&
               std::all_of(e.objectives.begin(), e.objectives.end(), [](const auto& v) { return v.has_value(); });
  return e;
}

std::vector<const Evaluation*> Evaluator::evaluate(const std::vector<std::vector<double>>& unit_points) {
  std::vector<const Evaluation*> out(unit_points.size(), nullptr);
  // The points of this batch; a point already known (or twice in the batch) runs once.
  std::vector<sweep::Point> todo;
  std::vector<std::vector<double>> todo_x;
  std::vector<std::vector<std::size_t>> todo_slots;  // which entries of `out` each new point fills
  std::unordered_map<std::string, std::size_t> in_batch;
  for (std::size_t i = 0; i < unit_points.size(); ++i) {
    const std::vector<double> x = values(unit_points[i]);
    sweep::Columns s = settings(x);
    s.emplace_back("solver.rtol", problem_.evaluation_rtol);
    s.emplace_back("solver.atol", problem_.evaluation_rtol);
    sweep::Point p = sweep::point_with(todo.size(), problem_.base, std::move(s), defaults_);
    if (auto it = by_hash_.find(p.hash); it != by_hash_.end()) {
      out[i] = it->second;
      ++cache_hits_;
      continue;
    }
    if (auto it = in_batch.find(p.hash); it != in_batch.end()) {
      todo_slots[it->second].push_back(i);
      ++cache_hits_;
      continue;
    }
    if (todo.size() >= remaining()) continue;  // past the budget
    in_batch.emplace(p.hash, todo.size());
    p.index = todo.size();
    todo.push_back(std::move(p));
    todo_x.push_back(x);
    todo_slots.push_back({i});
  }
  if (todo.empty() || cancelled()) {
    report_progress();
    return out;
  }
  std::vector<std::optional<sweep::Row>> rows(todo.size());
  sweep::SweepOptions so;
  so.jobs = jobs_;
  so.cancel = options_.cancel;
  so.progress_interval_s = 3600;  // this batch's own progress is not reported
  so.on_row = [&](const sweep::Row& row) { rows[row.index] = row; };
  so.runner = options_.runner;
  sweep::run_sweep(todo, so);
  // Recorded in batch order, whatever order the runs finished in: the same problem and seed give
  // the same evaluation sequence.
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (!rows[k]) continue;  // interrupted by cancellation
    store_.push_back(record(*rows[k], todo_x[k], todo[k]));
    const Evaluation* e = &store_.back();
    order_.push_back(e);
    by_hash_.emplace(e->request_hash, e);
    for (std::size_t slot : todo_slots[k]) out[slot] = e;
    if (e->feasible && (!best_ || signed_objective(*e, 0) < signed_objective(*best_, 0))) best_ = e;
    history_.push_back(best_ ? best_->objectives[0] : std::nullopt);
    if (options_.on_evaluation) options_.on_evaluation(*e);
  }
  report_progress();
  return out;
}

void Evaluator::report_progress() const {
  if (!options_.on_progress) return;
  Progress p;
  p.evaluations = order_.size();
  p.budget = problem_.max_evaluations;
  p.cache_hits = cache_hits_;
  if (best_) p.best = best_->objectives[0];
  p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (p.evaluations > 0 && p.elapsed_s > 0)
    p.eta_s = static_cast<double>(remaining()) * p.elapsed_s / static_cast<double>(p.evaluations);
  options_.on_progress(p);
}

}  // namespace eelab::optimize
