#include "optimize/nsga2_search.hpp"

#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <vector>

#include "optimize/penalty.hpp"

namespace eelab::optimize {

using nlohmann::json;

namespace {

// pagmo's user-defined problem: the unit cube, one signed, penalised fitness per objective.
// pagmo copies it; every copy points at the same Evaluator and penalties.
struct PagmoProblem {
  Evaluator* ev = nullptr;
  const std::vector<Penalty>* penalties = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& u) const { return batch_fitness(u); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const std::size_t n = ev->problem().vary.size(), m = ev->problem().objectives.size();
    std::vector<std::vector<double>> points;
    for (std::size_t i = 0; i + n <= dvs.size(); i += n) points.emplace_back(dvs.begin() + i, dvs.begin() + i + n);
    const auto evals = ev->evaluate(points);
    pagmo::vector_double f;
    f.reserve(points.size() * m);
    for (const Evaluation* e : evals)
      for (std::size_t k = 0; k < m; ++k) f.push_back((*penalties)[k].score(*ev, e, k));
    return f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const std::size_t n = ev->problem().vary.size();
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const { return ev->problem().objectives.size(); }
  std::string get_name() const { return "eelab optimization"; }
};

}  // namespace

json nsga2_search(Evaluator& ev) {
  const Problem& p = ev.problem();
  const std::size_t m = p.objectives.size();
  // Penalty scales from the box centre, per objective.
  const Evaluation* reference = ev.evaluate({std::vector<double>(p.vary.size(), 0.5)})[0];
  std::vector<Penalty> penalties;
  for (std::size_t k = 0; k < m; ++k) penalties.push_back(make_penalty(ev, reference, k));

  const std::size_t pop = p.method.population;
  const std::size_t left = ev.remaining();
  const std::size_t generations = left > pop ? (left - pop) / pop : 0;
  // Paper defaults of Deb et al. (2002) as in pagmo: crossover 0.95, distribution index 10,
  // mutation probability 1/n, mutation distribution index 50.
  const double cr = 0.95, eta_c = 10.0, eta_m = 50.0;
  const double mutation = 1.0 / static_cast<double>(p.vary.size());
  PagmoProblem udp{&ev, &penalties};
  pagmo::problem prob{udp};
  const pagmo::bfe bfe{pagmo::member_bfe{}};
  pagmo::population population(prob, bfe, static_cast<pagmo::population::size_type>(pop), p.seed);
  if (generations > 0 && !ev.cancelled()) {
    pagmo::nsga2 algo(static_cast<unsigned>(generations), cr, eta_c, mutation, eta_m, p.seed);
    algo.set_bfe(bfe);
    population = algo.evolve(population);
  }
  json scales = json::array();
  for (const auto& pen : penalties) scales.push_back(pen.scale);
  return {{"library", "pagmo " + std::to_string(PAGMO_VERSION_MAJOR) + "." + std::to_string(PAGMO_VERSION_MINOR) + "." +
                          std::to_string(PAGMO_VERSION_PATCH)},
          {"algorithm", "NSGA-II"},
          {"population", pop},
          {"generations", generations},
          {"crossover_probability", cr},
          {"crossover_distribution_index", eta_c},
          {"mutation_probability", mutation},
          {"mutation_distribution_index", eta_m},
          {"seed", p.seed},
          {"batch_evaluation", "one generation per sweep-engine batch"},
          {"penalty", {{"scales", scales}, {"weight", penalties.empty() ? 0.0 : penalties[0].weight}}}};
}

}  // namespace eelab::optimize
