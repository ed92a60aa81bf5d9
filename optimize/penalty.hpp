#pragma once
// The scalar a derivative-free global method minimises for a constrained problem: the signed
// objective plus a static penalty proportional to the relative constraint violation, and a fixed
// large value for a run without a value (diverged, time limit, invalid). Static (the same point
// always scores the same), so DIRECT's and CRS's model of the function stays consistent.
#include "optimize/evaluation.hpp"
#include "optimize/evaluator.hpp"

namespace eelab::optimize {

struct Penalty {
  double scale = 1;    // |signed objective| of a reference point (the box centre), or 1
  double weight = 10;  // penalty per unit of relative violation, in units of `scale`
  double failure() const { return 1e3 * scale; }
  // For objective k of `e` (nullptr: not evaluated, scored as a failure).
  double score(const Evaluator& ev, const Evaluation* e, std::size_t k = 0) const;
};

// The penalty scaled by the reference evaluation.
Penalty make_penalty(const Evaluator& ev, const Evaluation* reference, std::size_t k = 0);

}  // namespace eelab::optimize
