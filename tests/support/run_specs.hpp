#pragma once
// Run requests the server tests share: one that takes many slices, one that ends at once.
#include "sim/run_spec.hpp"

namespace eelab::test {

// A snake run that takes a while (slow gait, long distance): unstopped, many slices.
inline RunSpec slow_run() {
  RunSpec s;
  s.snake.gait.omega_deg_s = 20;
  s.stop.distance_m = 100;
  s.stop.max_time_s = 1e5;
  return s;
}

// A 3-link snake over 5 cm: done in milliseconds.
inline RunSpec quick_run() {
  RunSpec s;
  s.snake.params.links = 3;
  s.stop.distance_m = 0.05;
  s.solver.rtol = 1e-6;
  return s;
}

}  // namespace eelab::test
