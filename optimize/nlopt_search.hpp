#pragma once
// The single-objective search with NLopt: a global derivative-free method (DIRECT-L, CRS2-LM or
// ISRES) on the penalised objective (optimize/penalty.hpp), then a local polish from the best
// point (COBYLA with the constraints as NLopt inequality constraints, or BOBYQA without
// constraints) over the continuous fields, integer fields held at the best point's values.
//
// Parallel: the global phase runs one NLopt instance per sweep-engine job, each on its own slab
// of the first varied field (the unit interval cut in equal parts), in lockstep through a
// LockstepBatcher so that every round is one parallel batch on the sweep engine. Each instance
// seeds NLopt's (thread-local) random generator with seed + instance. The local polish is
// sequential (one point at a time).
#include <nlohmann/json.hpp>

#include "optimize/evaluator.hpp"

namespace eelab::optimize {

// Runs the search on `ev` (its problem has one objective) until the budget is spent or the
// methods stop; returns the optimizer's settings and what each phase did (for the output).
nlohmann::json nlopt_search(Evaluator& ev);

}  // namespace eelab::optimize
