#include "optimize/nlopt_search.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

#include "optimize/lockstep_batcher.hpp"
#include "optimize/penalty.hpp"

namespace eelab::optimize {

using nlohmann::json;

namespace {

using Function = std::function<double(const std::vector<double>&)>;

double trampoline(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  return (*static_cast<Function*>(data))(x);
}

nlopt::algorithm global_algorithm(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::direct_l: return nlopt::GN_DIRECT_L;
    case GlobalMethod::crs2_lm: return nlopt::GN_CRS2_LM;
    case GlobalMethod::isres: return nlopt::GN_ISRES;
    case GlobalMethod::mlsl_lds: return nlopt::G_MLSL_LDS;
  }
  return nlopt::GN_CRS2_LM;
}

std::string version_text() {
  return "NLopt " + std::to_string(nlopt::version_major()) + "." + std::to_string(nlopt::version_minor()) + "." +
         std::to_string(nlopt::version_bugfix());
}

// The point to polish from: the best feasible evaluation, else the one with the least violation.
const Evaluation* polish_start(const Evaluator& ev) {
  if (ev.best()) return ev.best();
  const Evaluation* start = nullptr;
  for (const Evaluation* e : ev.evaluations())
    if (e->status == "completed" && (!start || e->violation < start->violation)) start = e;
  return start;
}

}  // namespace

json nlopt_search(Evaluator& ev) {
  const Problem& p = ev.problem();
  const std::size_t n = p.vary.size();
  json report = {{"library", version_text()}};

  // The box centre: the reference of the penalty scale.
  const std::vector<double> centre(n, 0.5);
  const Evaluation* reference = ev.evaluate({centre})[0];
  const Penalty penalty = make_penalty(ev, reference);
  report["penalty"] = {{"scale", penalty.scale},
                       {"weight", penalty.weight},
                       {"failure_value", penalty.failure()},
                       {"reference_index", reference ? json(reference->index) : json(nullptr)}};

  // --- global phase -----------------------------------------------------------------------------
  const std::size_t global_budget = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::floor(p.method.global_share * static_cast<double>(p.max_evaluations))));
  const std::size_t global_left = global_budget > ev.simulations() ? global_budget - ev.simulations() : 0;
  // An instance needs room for its initial population (CRS2: 10 (n + 1)).
  const std::size_t min_per_instance = 10 * (n + 1);
  const std::size_t instances = std::max<std::size_t>(
      1, std::min<std::size_t>(ev.jobs(), global_left / std::max<std::size_t>(min_per_instance, 1)));
  const std::size_t per_instance = global_left / instances;
  const std::size_t global_start = ev.simulations();
  const nlopt::algorithm galgo = global_algorithm(p.method.global);
  std::vector<std::string> instance_results(instances);

  if (per_instance > 0 && !ev.cancelled()) {
    const std::size_t global_end = global_start + global_left;
    LockstepBatcher batcher(instances, [&](const std::vector<std::vector<double>>& points) {
      const auto evals = ev.evaluate(points);
      std::vector<double> scores;
      for (const Evaluation* e : evals) scores.push_back(penalty.score(ev, e));
      if (ev.simulations() >= global_end || ev.remaining() == 0 || ev.cancelled()) batcher.stop();
      return scores;
    });
    std::vector<std::thread> threads;
    for (std::size_t k = 0; k < instances; ++k) {
      threads.emplace_back([&, k] {
        try {
          nlopt::srand(p.seed + static_cast<unsigned long>(k));
          nlopt::opt opt(galgo, static_cast<unsigned>(n));
          std::vector<double> lo(n, 0.0), hi(n, 1.0);
          lo[0] = static_cast<double>(k) / static_cast<double>(instances);
          hi[0] = static_cast<double>(k + 1) / static_cast<double>(instances);
          opt.set_lower_bounds(lo);
          opt.set_upper_bounds(hi);
          Function f = [&](const std::vector<double>& u) {
            const auto v = batcher.evaluate(k, u);
            if (!v) throw nlopt::forced_stop();
            return *v;
          };
          opt.set_min_objective(trampoline, &f);
          opt.set_maxeval(static_cast<int>(per_instance));
          if (galgo == nlopt::G_MLSL_LDS) {  // MLSL's local searches: BOBYQA to a loose tolerance
            nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
            local.set_xtol_rel(1e-3);
            local.set_maxeval(static_cast<int>(std::max<std::size_t>(20, per_instance / 5)));
            opt.set_local_optimizer(local);
          }
          std::vector<double> x(n, 0.5);
          x[0] = 0.5 * (lo[0] + hi[0]);
          double fx = 0;
          const nlopt::result r = opt.optimize(x, fx);
          instance_results[k] = nlopt_result_to_string(static_cast<nlopt_result>(r));
        } catch (const nlopt::forced_stop&) {
          instance_results[k] = "stopped (budget)";
        } catch (const std::exception& e) {
          instance_results[k] = std::string("stopped: ") + e.what();
        }
        batcher.finish(k);
      });
    }
    try {
      batcher.run();
    } catch (...) {
      for (auto& t : threads) t.join();
      throw;
    }
    for (auto& t : threads) t.join();
  }
  const std::size_t global_done = ev.simulations() - global_start;
  report["global"] = {{"algorithm", nlopt_algorithm_name(static_cast<nlopt_algorithm>(galgo))},
                      {"nlopt_id", p.method.global == GlobalMethod::direct_l  ? "GN_DIRECT_L"
                                   : p.method.global == GlobalMethod::crs2_lm ? "GN_CRS2_LM"
                                   : p.method.global == GlobalMethod::isres   ? "GN_ISRES"
                                                                              : "G_MLSL_LDS"},
                      {"instances", instances},
                      {"partition", instances > 1 ? "equal slabs of " + p.vary[0].path : "none"},
                      {"evaluations_per_instance", per_instance},
                      {"evaluations", global_done},
                      {"seed", p.seed},
                      {"objective", "signed objective + weight * scale * relative constraint violation"},
                      {"instance_results", instance_results}};

  // --- local polish -------------------------------------------------------------------------------
  std::vector<std::size_t> cont;
  for (std::size_t i = 0; i < n; ++i)
    if (!p.vary[i].integer) cont.push_back(i);
  LocalMethod local = p.method.local;
  if (local == LocalMethod::automatic) local = p.constraints.empty() ? LocalMethod::bobyqa : LocalMethod::cobyla;
  const Evaluation* start = polish_start(ev);
  const std::size_t local_start = ev.simulations();
  json local_report = {{"method", to_string(local)}};
  const bool constrained = local == LocalMethod::cobyla && !p.constraints.empty();
  const nlopt::algorithm lalgo = local == LocalMethod::cobyla ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA;
  const double step = 0.05, xtol = 1e-4;
  // One polish from `from` over the continuous fields; returns what it did.
  auto polish = [&](const Evaluation* from) -> json {
    const std::vector<double> u0 = ev.unit(from->x);
    auto full = [&](const std::vector<double>& uc) {
      std::vector<double> u = u0;
      for (std::size_t i = 0; i < cont.size(); ++i) u[cont[i]] = uc[i];
      return u;
    };
    auto eval = [&](const std::vector<double>& uc) -> const Evaluation* {
      if (ev.cancelled()) throw nlopt::forced_stop();
      const Evaluation* e = ev.evaluate({full(uc)})[0];
      if (!e) throw nlopt::forced_stop();  // past the budget, or cancelled
      return e;
    };
    nlopt::opt opt(lalgo, static_cast<unsigned>(cont.size()));
    opt.set_lower_bounds(std::vector<double>(cont.size(), 0.0));
    opt.set_upper_bounds(std::vector<double>(cont.size(), 1.0));
    Function f = [&](const std::vector<double>& uc) {
      const Evaluation* e = eval(uc);
      return constrained
                 ? (e->status == "completed" && std::isfinite(ev.signed_objective(*e, 0)) ? ev.signed_objective(*e, 0)
                                                                                          : penalty.failure())
                 : penalty.score(ev, e);
    };
    opt.set_min_objective(trampoline, &f);
    // One NLopt inequality constraint g <= 0 per bound: relative shortfall (a missing value: 1).
    std::vector<Function> gs;
    gs.reserve(2 * p.constraints.size());
    if (constrained) {
      for (std::size_t c = 0; c < p.constraints.size(); ++c) {
        const Constraint& k = p.constraints[c];
        for (const bool is_min : {true, false}) {
          const std::optional<double> bound = is_min ? k.min : k.max;
          if (!bound) continue;
          gs.push_back([&, c, is_min, b = ev.search_bound(k, is_min),
                        sc = std::max(std::abs(*bound), 1e-9)](const std::vector<double>& uc) {
            const Evaluation* e = eval(uc);
            if (e->status != "completed" || !e->constraints[c]) return 1.0;
            const double v = *e->constraints[c];
            return is_min ? (b - v) / sc : (v - b) / sc;
          });
        }
      }
      for (auto& g : gs) opt.add_inequality_constraint(trampoline, &g, 0.0);
    }
    opt.set_initial_step(std::vector<double>(cont.size(), step));
    opt.set_xtol_rel(xtol);
    opt.set_maxeval(static_cast<int>(ev.remaining() + 1));  // + 1: the start point is cached
    std::vector<double> uc;
    for (std::size_t i : cont) uc.push_back(u0[i]);
    double fx = 0;
    const std::size_t before = ev.simulations();
    std::string outcome;
    try {
      outcome = nlopt_result_to_string(static_cast<nlopt_result>(opt.optimize(uc, fx)));
    } catch (const nlopt::forced_stop&) {
      outcome = "stopped (budget)";
    } catch (const std::exception& e) {
      outcome = std::string("stopped: ") + e.what();
    }
    return {{"start_index", from->index}, {"evaluations", ev.simulations() - before}, {"outcome", outcome}};
  };

  if (local != LocalMethod::none && start && !cont.empty() && ev.remaining() > 0 && !ev.cancelled()) {
    // Multi-start: once a polish has converged with budget left, polish again from the best
    // point (penalised score) farther than kSeparation (unit-cube distance / sqrt(n)) from every
    // earlier start and polish result, so the budget goes to other basins, not one twice.
    constexpr double kSeparation = 0.15;
    constexpr int kMaxPolishes = 8;
    const std::size_t min_left = 5 * (cont.size() + 1);
    std::vector<std::vector<double>> visited;
    auto distance = [&](const std::vector<double>& a, const std::vector<double>& b) {
      double d = 0;
      for (std::size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
      return std::sqrt(d / static_cast<double>(a.size()));
    };
    json polishes = json::array();
    for (int round = 0; round < kMaxPolishes && start && !ev.cancelled(); ++round) {
      const std::size_t first = ev.simulations();
      visited.push_back(ev.unit(start->x));
      polishes.push_back(polish(start));
      // The polish's own best point is visited too.
      const Evaluation* end = nullptr;
      for (std::size_t i = first; i < ev.simulations(); ++i) {
        const Evaluation* e = ev.evaluations()[i];
        if (!end || penalty.score(ev, e) < penalty.score(ev, end)) end = e;
      }
      if (end) visited.push_back(ev.unit(end->x));
      if (ev.remaining() < min_left) break;
      start = nullptr;
      for (const Evaluation* e : ev.evaluations()) {
        if (e->status != "completed") continue;
        const std::vector<double> u = ev.unit(e->x);
        bool apart = true;
        for (const auto& v : visited) apart = apart && distance(u, v) > kSeparation;
        if (apart && (!start || penalty.score(ev, e) < penalty.score(ev, start))) start = e;
      }
    }
    local_report = {{"method", to_string(local)},
                    {"algorithm", nlopt_algorithm_name(static_cast<nlopt_algorithm>(lalgo))},
                    {"nlopt_id", local == LocalMethod::cobyla ? "LN_COBYLA" : "LN_BOBYQA"},
                    {"fields", json::array()},
                    {"constraints", constrained ? "NLopt inequality constraints" : "penalised objective"},
                    {"initial_step", step},
                    {"xtol_rel", xtol},
                    {"multi_start",
                     {{"separation", kSeparation}, {"max_polishes", kMaxPolishes}, {"min_evaluations_left", min_left}}},
                    {"polishes", polishes}};
    for (std::size_t i : cont) local_report["fields"].push_back(p.vary[i].path);
  } else {
    local_report["skipped"] = local == LocalMethod::none ? "method none"
                              : !start                   ? "no completed point to start from"
                              : cont.empty()             ? "every varied field is an integer"
                                                         : "no evaluations left";
  }
  local_report["evaluations"] = ev.simulations() - local_start;
  report["local"] = local_report;
  return report;
}

}  // namespace eelab::optimize
