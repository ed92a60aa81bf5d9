#pragma once
// The multi-objective search with pagmo2's NSGA-II: a population in the unit cube, evaluated a
// generation at a time as one batch on the sweep engine (a pagmo batch fitness evaluator
// calling the Evaluator), the objectives signed for minimisation and penalised like the
// single-objective search (optimize/penalty.hpp) when a point breaks a constraint or fails.
// The Pareto front itself is taken afterwards from every feasible evaluation (optimize/pareto.hpp).
#include <nlohmann/json.hpp>

#include "optimize/evaluator.hpp"

namespace eelab::optimize {

nlohmann::json nsga2_search(Evaluator& ev);

}  // namespace eelab::optimize
