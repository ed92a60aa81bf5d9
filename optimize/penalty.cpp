#include "optimize/penalty.hpp"

#include <cmath>

namespace eelab::optimize {

double Penalty::score(const Evaluator& ev, const Evaluation* e, std::size_t k) const {
  if (!e || e->status != "completed") return failure();
  const double f = ev.signed_objective(*e, k);
  if (!std::isfinite(f)) return failure();
  return f + weight * scale * e->violation;
}

Penalty make_penalty(const Evaluator& ev, const Evaluation* reference, std::size_t k) {
  Penalty p;
  if (reference) {
    const double f = ev.signed_objective(*reference, k);
    if (std::isfinite(f) && std::abs(f) > 0) p.scale = std::abs(f);
  }
  return p;
}

}  // namespace eelab::optimize
