#pragma once
// Random snake states and joint torques for the model and system tests (fixed seeds in the
// callers). The draws are in a fixed order (n angles, p, n rates, ṗ), so a seed gives the same
// state in every test that uses the same ranges.

#include <Eigen/Dense>

#include <numbers>
#include <random>

namespace eelab::test {

// Half-widths of the uniform ranges: θ ∈ [−angle, angle] rad, p ∈ [−position, position] m,
// θ̇ ∈ [−rate, rate] rad/s, ṗ ∈ [−velocity, velocity] m/s.
struct SnakeStateRanges {
  double angle = std::numbers::pi, position = 2, rate = 1.5, velocity = 0.5;
};

// A random state of n links (size 2n + 4); by default θ ∈ [−π, π], p ∈ [−2, 2] m,
// θ̇ ∈ [−1.5, 1.5] rad/s, ṗ ∈ [−0.5, 0.5] m/s.
inline Eigen::VectorXd random_snake_state(int n, std::mt19937& rng, const SnakeStateRanges& r = {}) {
  std::uniform_real_distribution<double> ang(-r.angle, r.angle), pos(-r.position, r.position), rate(-r.rate, r.rate),
      vel(-r.velocity, r.velocity);
  Eigen::VectorXd x(2 * n + 4);
  for (int i = 0; i < n; ++i) x[i] = ang(rng);
  x[n] = pos(rng);
  x[n + 1] = pos(rng);
  for (int i = 0; i < n; ++i) x[n + 2 + i] = rate(rng);
  x[2 * n + 2] = vel(rng);
  x[2 * n + 3] = vel(rng);
  return x;
}

// Random joint torques u ∈ [−1, 1] N m (size n−1).
inline Eigen::VectorXd random_joint_torques(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> torque(-1, 1);
  Eigen::VectorXd u(n - 1);
  for (int k = 0; k < n - 1; ++k) u[k] = torque(rng);
  return u;
}

}  // namespace eelab::test
