#include "sim/run_driver.hpp"

#include <boost/math/tools/roots.hpp>
#include <chrono>
#include <cmath>

#include "sim/simulate.hpp"

namespace eelab {

namespace {
bool bounded(const Eigen::VectorXd& v) { return v.allFinite() && (v.size() == 0 || v.cwiseAbs().maxCoeff() < 1e12); }
}  // namespace

RunDriver::RunDriver(RobotSystem& sys, const StopSpec& stop, const SolverSettings& solver, const OutputSpec& output,
                     const RunHooks& hooks)
    : sys_(sys), stop_(stop), solver_(solver), output_(output), hooks_(hooks),
      maxima_({&RobotSystem::speed, &RobotSystem::forward_speed}, sys.state_size()),
      wall0_(std::chrono::steady_clock::now()) {
  res_.solver = solver;
  res_.mass_kg = sys.mass_kg();
  integ_ = make_integrator(sys, solver);
  const int nx = sys.state_size(), nq = sys.quadrature_size();
  x0_.resize(nx);
  sys.initial_state(x0_.data());
  x_ = x_now_ = x_good_ = x0_;
  q_ = q_now_ = q_good_ = Eigen::VectorXd::Zero(nq);
  p0_ = sys.position(x0_.data());
  maxima_.start(sys, x0_.data());
  integ_->reset(0.0, x0_.data(), q_.data());
  dt_out_ = output.rate_hz > 0 ? 1.0 / output.rate_hz : 0.0;
  period_ = sys.cycle_period_s();
  g_prev_ = -stop.distance_m;
  visit(0.0);
}

RunDriver::~RunDriver() = default;

void RunDriver::at(double t) {
  if (stepped_) {
    integ_->interpolate(t, x_.data(), q_.data());
  } else {
    x_ = x_now_;
    q_ = q_now_;
  }
}

double RunDriver::distance_now() { return covered_distance(stop_.metric, p0_, sys_.position(x_.data()), q_[kPath]); }

Sample RunDriver::sample_at(double t) {
  const Eigen::Vector3d p = sys_.position(x_.data()), a = sys_.attitude(x_.data());
  return {
      t,           p.x(),         p.y(), p.z(), a.x(), a.y(), a.z(), sys_.speed(x_.data()), sys_.power(t, x_.data()),
      q_[kEnergy], distance_now()};
}

void RunDriver::emit(double t) {
  const Sample s = sample_at(t);
  maxima_.take(0, s.speed_m_s);
  if (hooks_.on_sample) hooks_.on_sample(s, x_.data());
  if (hooks_.keep_samples) res_.samples.push_back(s);
}

// Output samples and gait-cycle boundaries with times up to t_to (each visited once).
void RunDriver::visit(double t_to) {
  if (dt_out_ > 0) {
    while (next_sample_ * dt_out_ <= t_to) {
      const double ts = next_sample_ * dt_out_;
      at(ts);
      emit(ts);
      ++next_sample_;
    }
  }
  if (period_ > 0) {
    while (next_cycle_ * period_ <= t_to) {
      at(next_cycle_ * period_);
      cycle_energy_ = q_[kEnergy] - last_cycle_start_energy_;
      last_cycle_start_energy_ = q_[kEnergy];
      have_cycle_ = true;
      ++next_cycle_;
    }
  }
}

bool RunDriver::advance(double target) {
  if (done_) return true;
  for (;;) {
    // The run ends inside the current step: emit up to the target or the end, whichever is first.
    if (stepped_) {
      const double bound = std::min({step_b_, target, ending_ ? t_end_ : step_b_});
      visit(bound);
      t_now_ = std::max(t_now_, bound);
      if (ending_ && t_now_ >= t_end_) {
        done_ = true;
        return true;
      }
      if (t_now_ >= target) return false;
    }
    if (hooks_.cancel && hooks_.cancel->load(std::memory_order_relaxed)) {
      cancel();
      return true;
    }
    if (!integ_->step(stop_.max_time_s)) {
      status_ = RunStatus::diverged;
      res_.message = integ_->error().empty() ? "solver step failed" : integ_->error();
      done_ = true;
      return true;
    }
    const double ta = integ_->t_prev(), tb = integ_->t();
    stepped_ = true;
    integ_->interpolate(tb, x_.data(), q_.data());
    if (!bounded(x_) || !bounded(q_)) {
      status_ = RunStatus::diverged;
      res_.message = "state became non-finite or unbounded at t = " + std::to_string(tb) + " s";
      done_ = true;
      return true;
    }
    // rk45 (odeint's dense-output stepper) does not honour t_stop, so its last step may end past
    // max_time_s; nothing after max_time_s belongs to the run. CVODES stops exactly at t_stop.
    const double tc = std::min(tb, stop_.max_time_s);
    if (tc < tb) integ_->interpolate(tc, x_.data(), q_.data());
    t_good_ = tc;
    x_good_ = x_;
    q_good_ = q_;
    const double g_b = distance_now() - stop_.distance_m;
    step_a_ = ta;
    step_b_ = tc;
    if (g_prev_ < 0.0 && g_b >= 0.0) {
      // Distance reached in (ta, tc]: locate it on the dense output (TOMS 748).
      auto g = [&](double t) {
        integ_->interpolate(t, x_.data(), q_.data());
        return distance_now() - stop_.distance_m;
      };
      const double ga = g(ta);
      double te = tc;
      if (ga < 0.0) {
        boost::uintmax_t iters = 100;
        const auto r =
            boost::math::tools::toms748_solve(g, ta, tc, ga, g_b, boost::math::tools::eps_tolerance<double>(52), iters);
        te = 0.5 * (r.first + r.second);
      }
      t_end_ = te;
      status_ = RunStatus::completed;
      ending_ = true;
      integ_->interpolate(te, x_.data(), q_.data());
    } else {
      if (tc >= stop_.max_time_s) {
        t_end_ = stop_.max_time_s;
        status_ = RunStatus::time_limit;
        ending_ = true;
      }
    }
    // The maxima over this step up to the end of the run if it ends inside (else they included
    // states past the end: a run's max speed exceeded every speed it actually had), located on
    // the dense output.
    // x_ holds the state at that time (tc, or the event's te).
    maxima_.update(*integ_, sys_, ending_ ? t_end_ : tc, x_.data());
    g_prev_ = g_b;
  }
}

const Eigen::VectorXd& RunDriver::state_now() {
  at(t_now_);
  x_now_ = x_;
  q_now_ = q_;
  return x_now_;
}

const Eigen::VectorXd& RunDriver::quadratures_now() {
  state_now();
  return q_now_;
}

void RunDriver::restart_at_now() {
  if (done_) return;
  state_now();
  const SolverStats s = integ_->stats();
  stats_before_restarts_.steps += s.steps;
  stats_before_restarts_.rhs_evals += s.rhs_evals;
  stats_before_restarts_.jacobian_evals += s.jacobian_evals;
  stats_before_restarts_.failed_steps += s.failed_steps;
  integ_->reset(t_now_, x_now_.data(), q_now_.data());
  stepped_ = false;
  ending_ = false;
  maxima_.restart();
  x_ = x_now_;
  q_ = q_now_;
  g_prev_ = distance_now() - stop_.distance_m;
}

void RunDriver::cancel() {
  if (finished_) return;
  if (!done_) {
    state_now();
    x_good_ = x_now_;
    q_good_ = q_now_;
    t_good_ = t_now_;
  }
  status_ = RunStatus::cancelled;
  res_.message = "cancelled";
  done_ = true;
}

RunResult RunDriver::finish() {
  finished_ = true;
  double t_end = t_end_;
  if (status_ == RunStatus::diverged || status_ == RunStatus::cancelled) {
    t_end = t_good_;
    x_ = x_good_;
    q_ = q_good_;
  } else {
    at(t_end);
  }
  const Sample fin = sample_at(t_end);
  // The end point, unless it was the last grid sample. (Asking res_.samples failed with
  // keep_samples = false: on_sample then saw the last sample twice.)
  const bool end_was_sampled = next_sample_ > 0 && (next_sample_ - 1) * dt_out_ >= t_end;
  if (dt_out_ > 0 && !end_was_sampled) {
    if (hooks_.on_sample) hooks_.on_sample(fin, x_.data());
    if (hooks_.keep_samples) res_.samples.push_back(fin);
  }
  res_.max_speed_m_s = maxima_.value(0);
  res_.max_forward_speed_m_s = maxima_.value(1);
  res_.status = status_;
  res_.reached = status_ == RunStatus::completed;
  if (status_ == RunStatus::completed) res_.message = "distance reached";
  if (status_ == RunStatus::time_limit) res_.message = "time limit reached before the distance";
  res_.final_sample = fin;
  res_.time_s = t_end;
  res_.distance_m = fin.distance_m;
  res_.energy_j = q_[kEnergy];
  res_.energy_abs_j = q_[kEnergyAbs];
  res_.energy_positive_j = q_[kEnergyPos];
  res_.breakdown_energy_j.assign(q_.data() + kBreakdown, q_.data() + kBreakdown + sys_.breakdown_size());
  if (res_.distance_m > 0.0) res_.cot = res_.energy_j / (res_.mass_kg * kGravity * res_.distance_m);
  if (t_end > 0.0) {
    res_.mean_power_w = res_.energy_j / t_end;
    res_.mean_speed_m_s = res_.distance_m / t_end;
  }
  if (period_ > 0 && have_cycle_) {
    res_.cycle_energy_j = cycle_energy_;
    res_.cycle_power_w = cycle_energy_ / period_;
  }
  res_.audit = sys_.audit(x0_.data(), x_.data(), q_.data());
  res_.stats = integ_->stats();
  res_.stats.steps += stats_before_restarts_.steps;
  res_.stats.rhs_evals += stats_before_restarts_.rhs_evals;
  res_.stats.jacobian_evals += stats_before_restarts_.jacobian_evals;
  res_.stats.failed_steps += stats_before_restarts_.failed_steps;
  res_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return std::move(res_);
}

}  // namespace eelab
