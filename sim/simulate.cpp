#include "sim/simulate.hpp"

#include <boost/math/tools/roots.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "sim/rov_system.hpp"
#include "sim/snake_system.hpp"

namespace eelab {

std::unique_ptr<RobotSystem> make_robot_system(const RunSpec& spec) {
  if (spec.robot == RobotKind::snake) return std::make_unique<SnakeSystem>(spec.snake);
  return std::make_unique<RovSystem>(spec.rov);
}

double covered_distance(DistanceMetric metric, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double path) {
  const Eigen::Vector3d d = p1 - p0;
  switch (metric) {
    case DistanceMetric::euclidean: return d.norm();
    case DistanceMetric::x: return d.x();
    case DistanceMetric::rise: return -d.z();  // NED: up is −z
    case DistanceMetric::horizontal: return d.head<2>().norm();
    case DistanceMetric::path: return path;
  }
  return 0.0;
}

namespace {

struct Driver {
  RobotSystem& sys;
  const StopSpec& stop;
  const OutputSpec& output;
  const RunHooks& hooks;
  Integrator& integ;
  int nx, nq;
  Eigen::VectorXd x0, x, q;
  Eigen::Vector3d p0;

  void at(double t) { integ.interpolate(t, x.data(), q.data()); }
  double distance_now() { return covered_distance(stop.metric, p0, sys.position(x.data()), q[kPath]); }

  Sample sample(double t) {
    const Eigen::Vector3d p = sys.position(x.data()), a = sys.attitude(x.data());
    return {t, p.x(), p.y(), p.z(), a.x(), a.y(), a.z(), sys.speed(x.data()), sys.power(t, x.data()),
            q[kEnergy], distance_now()};
  }
};

bool finite(const Eigen::VectorXd& v) { return v.allFinite() && v.cwiseAbs().maxCoeff() < 1e12; }

}  // namespace

RunResult simulate(RobotSystem& sys, const StopSpec& stop, const SolverSettings& solver, const OutputSpec& output,
                   const RunHooks& hooks) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult res;
  res.solver = solver;
  res.mass_kg = sys.mass_kg();

  auto integ = make_integrator(sys, solver);
  Driver d{sys, stop, output, hooks, *integ, sys.state_size(), sys.quadrature_size(), {}, {}, {}, {}};
  d.x0.resize(d.nx);
  d.x.resize(d.nx);
  d.q = Eigen::VectorXd::Zero(d.nq);
  sys.initial_state(d.x0.data());
  d.x = d.x0;
  d.p0 = sys.position(d.x0.data());
  res.max_speed_m_s = sys.speed(d.x0.data());
  res.max_forward_speed_m_s = sys.forward_speed(d.x0.data());
  integ->reset(0.0, d.x0.data(), d.q.data());

  const double dt_out = output.rate_hz > 0 ? 1.0 / output.rate_hz : 0.0;
  long next_sample = 0;
  const double period = sys.cycle_period_s();
  long next_cycle = 1;
  double last_cycle_start_energy = 0.0, cycle_energy = std::numeric_limits<double>::quiet_NaN();
  bool have_cycle = false;

  auto emit = [&](double t) {
    const Sample s = d.sample(t);
    res.max_speed_m_s = std::max(res.max_speed_m_s, s.speed_m_s);
    if (hooks.on_sample) hooks.on_sample(s, d.x.data());
    if (hooks.keep_samples) res.samples.push_back(s);
  };
  // Output samples and cycle boundaries with times in (t_from, t_to] (t = 0 included once).
  auto visit = [&](double t_to) {
    if (dt_out > 0) {
      while (next_sample * dt_out <= t_to) {
        const double ts = next_sample * dt_out;
        d.at(ts);
        emit(ts);
        ++next_sample;
      }
    }
    if (period > 0) {
      while (next_cycle * period <= t_to) {
        d.at(next_cycle * period);
        cycle_energy = d.q[kEnergy] - last_cycle_start_energy;
        last_cycle_start_energy = d.q[kEnergy];
        have_cycle = true;
        ++next_cycle;
      }
    }
  };

  // Last state that passed the divergence check, used when a run stops abnormally.
  double t_good = 0.0;
  Eigen::VectorXd x_good = d.x0, q_good = d.q;
  double t_end = 0.0;
  double g_prev = -stop.distance_m;
  RunStatus status = RunStatus::time_limit;
  bool done = false;
  visit(0.0);
  while (!done) {
    if (hooks.cancel && hooks.cancel->load(std::memory_order_relaxed)) {
      status = RunStatus::cancelled;
      res.message = "cancelled";
      break;
    }
    if (!integ->step(stop.max_time_s)) {
      status = RunStatus::diverged;
      res.message = integ->error().empty() ? "solver step failed" : integ->error();
      break;
    }
    const double ta = integ->t_prev(), tb = integ->t();
    d.at(tb);
    if (!finite(d.x) || !finite(d.q)) {
      status = RunStatus::diverged;
      res.message = "state became non-finite or unbounded at t = " + std::to_string(tb) + " s";
      break;
    }
    t_good = tb;
    x_good = d.x;
    q_good = d.q;
    res.max_speed_m_s = std::max(res.max_speed_m_s, sys.speed(d.x.data()));
    res.max_forward_speed_m_s = std::max(res.max_forward_speed_m_s, sys.forward_speed(d.x.data()));
    const double g_b = d.distance_now() - stop.distance_m;
    if (g_prev < 0.0 && g_b >= 0.0) {
      // Distance reached in (ta, tb]: locate it on the dense output (TOMS 748).
      auto g = [&](double t) {
        d.at(t);
        return d.distance_now() - stop.distance_m;
      };
      boost::uintmax_t iters = 100;
      const double ga = g(ta);
      double te = tb;
      if (ga < 0.0) {
        const auto r = boost::math::tools::toms748_solve(g, ta, tb, ga, g_b,
                                                         boost::math::tools::eps_tolerance<double>(52), iters);
        te = 0.5 * (r.first + r.second);
      }
      t_end = te;
      status = RunStatus::completed;
      done = true;
    } else if (tb >= stop.max_time_s) {
      t_end = stop.max_time_s;
      status = RunStatus::time_limit;
      done = true;
    }
    g_prev = g_b;
    visit(done ? t_end : tb);
  }

  // Final state and result.
  if (status == RunStatus::diverged || status == RunStatus::cancelled) {
    t_end = t_good;
    d.x = x_good;
    d.q = q_good;
  } else {
    d.at(t_end);
  }
  const Sample fin = d.sample(t_end);
  if (dt_out > 0 && (res.samples.empty() || res.samples.back().t_s < t_end)) {
    if (hooks.on_sample) hooks.on_sample(fin, d.x.data());
    if (hooks.keep_samples) res.samples.push_back(fin);
  }
  res.status = status;
  res.reached = status == RunStatus::completed;
  if (status == RunStatus::completed) res.message = "distance reached";
  if (status == RunStatus::time_limit) res.message = "time limit reached before the distance";
  res.final_sample = fin;
  res.time_s = t_end;
  res.distance_m = fin.distance_m;
  res.energy_j = d.q[kEnergy];
  res.energy_abs_j = d.q[kEnergyAbs];
  res.energy_positive_j = d.q[kEnergyPos];
  res.breakdown_energy_j.assign(d.q.data() + kBreakdown, d.q.data() + kBreakdown + sys.breakdown_size());
  if (res.distance_m > 0.0) res.cot = res.energy_j / (res.mass_kg * kGravity * res.distance_m);
  if (t_end > 0.0) {
    res.mean_power_w = res.energy_j / t_end;
    res.mean_speed_m_s = res.distance_m / t_end;
  }
  if (period > 0 && have_cycle) {
    res.cycle_energy_j = cycle_energy;
    res.cycle_power_w = cycle_energy / period;
  }
  res.audit = sys.audit(d.x0.data(), d.x.data(), d.q.data());
  res.stats = integ->stats();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

RunResult simulate(const RunSpec& spec, const RunHooks& hooks) {
  auto sys = make_robot_system(spec);
  return simulate(*sys, spec.stop, spec.solver, spec.output, hooks);
}

}  // namespace eelab
