#pragma once
// Shared set-up of the eelab benchmarks: run specifications as the benchmarks define them,
// a representative snake state, and a RobotSystem decorator that counts (and optionally
// times) the callbacks the integrators make.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "sim/robot_system.hpp"
#include "sim/run_spec.hpp"
#include "sim/snake_system.hpp"

namespace eelab::bench {

// Each benchmark program's own: registers the benchmarks it builds at run time (called by the
// shared main(), bench/bench_main.cpp, before Google Benchmark reads its flags).
void register_benchmarks();

// The snake with n links and every other value a RunSpec default (lateral, α = 30°,
// ω = 120°/s, δ = 40°, kp = 200, kd = 5).
inline SnakeSpec snake_spec(int links) {
  SnakeSpec s;
  s.params.links = links;
  return s;
}

// A snake state that exercises every term of the RHS: the initial state of the gait
// (φ = φ*(0), φ̇ = φ̇*(0)) with a heading, a CM velocity (so that drag and the |v|v terms
// are non-trivial) and a heading rate added. Deterministic.
inline std::vector<double> snake_state(const SnakeSystem& sys) {
  const int n = sys.model().links();
  std::vector<double> x(sys.state_size());
  sys.initial_state(x.data());
  for (int i = 0; i < n; ++i) {
    x[i] += 0.3;           // heading θ̄ = 0.3 rad
    x[n + 2 + i] += 0.05;  // heading rate
  }
  x[n] = 0.7;           // px
  x[n + 1] = -0.2;      // py
  x[2 * n + 2] = 0.12;  // ṗx
  x[2 * n + 3] = 0.03;  // ṗy
  return x;
}

constexpr double kRhsTime = 0.37;  // t of the RHS micro-benchmarks [s]

// The n = 10 run of the task: RunSpec defaults (snake, lateral, α = 30°, ω = 120°/s, δ = 40°,
// 4 m Euclidean, max 1000 s, 50 Hz output) with the given method and rtol = atol = tol.
inline RunSpec snake_run_spec(SolverMethod method, double tol, double rate_hz = 50.0) {
  RunSpec r;
  r.robot = RobotKind::snake;
  r.snake = snake_spec(10);
  r.solver.method = method;
  r.solver.rtol = r.solver.atol = tol;
  r.output.rate_hz = rate_hz;
  return r;
}

// The ROV run of the task: RovSpec defaults (τx = 2000 N, ν(0) = [0 0 −2 0 0 0]), stop when it
// has risen 4 m (max 600 s), rtol = atol = tol.
inline RunSpec rov_run_spec(SolverMethod method, double tol, double rate_hz = 50.0) {
  RunSpec r;
  r.robot = RobotKind::rov;
  r.stop.metric = DistanceMetric::rise;
  r.stop.distance_m = 4.0;
  r.stop.max_time_s = 600.0;
  r.solver.method = method;
  r.solver.rtol = r.solver.atol = tol;
  r.output.rate_hz = rate_hz;
  return r;
}

// Forwards everything to a RobotSystem and counts rhs / quadrature_rhs calls; with `timed`
// it also accumulates the wall time spent inside them (costs ~2 clock reads per call, so it
// is only used by the diagnostic benchmarks, never by the headline ones).
class CountingSystem final : public RobotSystem {
 public:
  CountingSystem(RobotSystem& inner, bool timed) : in_(inner), timed_(timed) {}

  long rhs_calls = 0, quad_calls = 0;
  long quad_at_last_rhs = 0;  // quadrature calls at exactly the (t, x) of the preceding rhs call
  double rhs_seconds = 0.0, quad_seconds = 0.0;

  int state_size() const override { return in_.state_size(); }
  int quadrature_size() const override { return in_.quadrature_size(); }
  bool rhs(double t, const double* x, double* xdot) override {
    ++rhs_calls;
    last_t_ = t;
    last_x_.assign(x, x + in_.state_size());
    if (!timed_) return in_.rhs(t, x, xdot);
    const auto t0 = Clock::now();
    const bool ok = in_.rhs(t, x, xdot);
    rhs_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return ok;
  }
  bool quadrature_rhs(double t, const double* x, double* qdot) override {
    ++quad_calls;
    if (t == last_t_ && std::equal(last_x_.begin(), last_x_.end(), x)) ++quad_at_last_rhs;
    if (!timed_) return in_.quadrature_rhs(t, x, qdot);
    const auto t0 = Clock::now();
    const bool ok = in_.quadrature_rhs(t, x, qdot);
    quad_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return ok;
  }
  void initial_state(double* x) const override { in_.initial_state(x); }
  double mass_kg() const override { return in_.mass_kg(); }
  int breakdown_size() const override { return in_.breakdown_size(); }
  Eigen::Vector3d position(const double* x) const override { return in_.position(x); }
  Eigen::Vector3d attitude(const double* x) const override { return in_.attitude(x); }
  double speed(const double* x) const override { return in_.speed(x); }
  double forward_speed(const double* x) const override { return in_.forward_speed(x); }
  double power(double t, const double* x) override { return in_.power(t, x); }
  double cycle_period_s() const override { return in_.cycle_period_s(); }
  void apply(double t, const InputEvent& event) override { in_.apply(t, event); }
  EnergyAudit audit(const double* x0, const double* x1, const double* q1) override { return in_.audit(x0, x1, q1); }

 private:
  using Clock = std::chrono::steady_clock;
  RobotSystem& in_;
  bool timed_;
  double last_t_ = -1.0;
  std::vector<double> last_x_;
};

}  // namespace eelab::bench
