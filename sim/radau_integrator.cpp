#include "sim/radau_integrator.hpp"

#include "sim/shifted_lu.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

namespace eelab {

const RadauTableau& radau_tableau() {
  static const RadauTableau tab = [] {
    RadauTableau r;
    const double s6 = std::sqrt(6.0);
    r.c << (4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0;
    // Collocation: row i of A solves V a_i = (c_i^k / k)_k with V_kj = c_j^(k−1).
    Eigen::Matrix3d V, R, Vc;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        V(k, j) = std::pow(r.c(j), k);
        R(k, j) = std::pow(r.c(j), k + 1) / (k + 1);
        Vc(j, k) = std::pow(r.c(j), k + 1);
      }
    r.A = V.partialPivLu().solve(R).transpose();
    r.b = r.A.row(2).transpose();
    const Eigen::Matrix3d Ainv = r.A.inverse();
    Eigen::EigenSolver<Eigen::Matrix3d> es(Ainv);
    int real_i = 0, cplx_i = 0;
    for (int i = 0; i < 3; ++i) {
      const std::complex<double> l = es.eigenvalues()(i);
      if (std::abs(l.imag()) < 1e-12 * std::abs(l)) real_i = i;
      else if (l.imag() > 0) cplx_i = i;
    }
    r.gamma = es.eigenvalues()(real_i).real();
    r.alpha = es.eigenvalues()(cplx_i).real();
    r.beta = es.eigenvalues()(cplx_i).imag();
    const Eigen::Vector3cd v1 = es.eigenvectors().col(real_i), v = es.eigenvectors().col(cplx_i);
    r.T.col(0) = v1.real();
    r.T.col(1) = v.real();
    r.T.col(2) = v.imag();
    r.TI = r.T.inverse();
    // Embedded order 3: b̂₀ = 1/γ at t_n, b̂ at c with Σ b̂_i c_i^(k−1) = 1/k − [k = 1]/γ.
    const Eigen::Vector3d rhs(1.0 - 1.0 / r.gamma, 0.5, 1.0 / 3.0);
    r.bhat = V.partialPivLu().solve(rhs);
    // ŷ − y = h(b̂₀ f_n + Σ (b̂_i − b_i) F_i) and h F = A⁻¹ Z; scaled by γ for (γ/h − J)⁻¹.
    r.E = r.gamma * Ainv.transpose() * (r.bhat - r.b);
    r.P = Vc.inverse();
    return r;
  }();
  return tab;
}

namespace {

constexpr int kNewtonMaxIter = 7;
constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
// After an accepted step whose Newton iteration needed more than 2 iterations at a contraction
// rate above this, the Jacobian is recomputed (docs/benchmarks.md, issue 14 goal 1).
constexpr double kJacobianRate = 0.1;

class RadauIntegrator final : public Integrator {
 public:
  RadauIntegrator(OdeSystem& system, const SolverSettings& settings)
      : sys_(system), set_(settings), tab_(radau_tableau()), n_(system.state_size()), nq_(system.quadrature_size()) {
    y_.resize(n_), ynew_.resize(n_), f0_.resize(n_), fnew_.resize(n_), ytmp_.resize(n_), ftmp_.resize(n_);
    sc_.resize(n_), err_.resize(n_), r1_.resize(n_), d1_.resize(n_), yold_.resize(n_);
    Z_.resize(n_, 3), W_.resize(n_, 3), F_.resize(n_, 3), FW_.resize(n_, 3), Qy_.resize(n_, 3);
    m_ = sys_.second_order_size();
    if (m_ <= 0 || 2 * m_ != n_) m_ = 0;  // a structure that does not fit the state is ignored
    J_.resize(m_ > 0 ? m_ : n_, n_);
    rc_.resize(n_), dc_.resize(n_);
    lur_.resize(n_, m_);
    luc_.resize(n_, m_);
    // Radau's error estimate is of order 3 while the solution is of order 5, so the tolerance
    // asked for is met with a looser internal one: Hairer & Wanner's RADAU5 takes
    // rtol' = 0.1 rtol^(2/3) and atol' = rtol' · atol / rtol.
    set_.rtol = std::max(set_.rtol, 10.0 * kEps);  // (the request's limit is 1e-14)
    const double rtol = 0.1 * std::pow(set_.rtol, 2.0 / 3.0);
    set_.atol *= rtol / set_.rtol;
    set_.rtol = rtol;
    q_.resize(nq_), qnew_.resize(nq_), qold_.resize(nq_), g0_.resize(nq_), gtmp_.resize(nq_), errq_.resize(nq_);
    G_.resize(nq_, 3), Zq_.resize(nq_, 3), Qq_.resize(nq_, 3);
    newton_tol_ = std::max(10.0 * kEps / set_.rtol, std::min(0.03, std::sqrt(set_.rtol)));
  }

  void reset(double t0, const double* x0, const double* q0) override {
    std::copy(x0, x0 + n_, y_.data());
    if (nq_ > 0) std::copy(q0, q0 + nq_, q_.data());
    t_ = t_prev_ = t0;
    stats_ = SolverStats{};
    error_.clear();
    stepped_ = false;
    first_ = true;
    have_old_ = false;
    lu_valid_ = false;
    ok_ = eval_f(t_, y_, f0_) && eval_g(t_, y_, g0_);
    if (!ok_) {
      error_ = "radau: the right-hand side is not finite at the initial state";
      return;
    }
    jacobian(t_, y_, f0_);
    h_abs_ = initial_step();
  }

  bool step(double t_stop) override {
    if (!ok_ || t_stop <= t_) return false;
    if (stats_.steps >= set_.max_steps) {
      error_ = "radau: maximum number of steps reached";
      return false;
    }
    bool rejected = false;
    for (;;) {
      double h = h_abs_;
      if (set_.max_step_s > 0) h = std::min(h, set_.max_step_s);
      // A step that would end just short of t_stop is stretched to it (as RADAU5 does), so no
      // remainder of a few ulps is left; a remainder that small asked for explicitly is taken.
      const bool to_stop = t_ + 1.0001 * h >= t_stop;
      if (to_stop) h = t_stop - t_;
      if (!to_stop && !(h > 10.0 * kEps * std::abs(t_))) {
        error_ = "radau: no progress at t = " + std::to_string(t_) +
                 " s (step size below the resolution of t; the right-hand side keeps failing?)";
        return false;
      }
      if ((!lu_valid_ || h != h_lu_) && !factorize(h)) {
        // A singular Newton matrix: a fresh Jacobian, else a smaller step.
        if (!jac_current_) jacobian(t_, y_, f0_);
        else h_abs_ = 0.5 * h, rejected = true;
        lu_valid_ = false;
        continue;
      }

      // Starting guess: the previous step's collocation polynomial, extrapolated.
      if (have_old_ && !rejected) {
        for (int i = 0; i < 3; ++i) {
          const double s = 1.0 + tab_.c(i) * h / h_last_;
          Z_.col(i).setZero();
          double sk = 1.0;
          for (int k = 0; k < 3; ++k) {
            sk *= s;
            Z_.col(i) += (sk - 1.0) * Qy_.col(k);
          }
        }
      } else {
        Z_.setZero();
      }
      W_.noalias() = Z_ * tab_.TI.transpose();

      int iters = 0;
      double rate = -1.0;
      const bool converged = newton(h, iters, rate);
      if (!converged) {
        if (!jac_current_) {
          jacobian(t_, y_, f0_);
        } else {
          h_abs_ = 0.5 * h;
          rejected = true;
        }
        lu_valid_ = false;
        continue;
      }

      ynew_ = y_ + Z_.col(2);
      // Error estimate of the state, filtered through (γ/h − J)⁻¹.
      r1_ = f0_;
      for (int i = 0; i < 3; ++i) r1_ += (tab_.E(i) / h) * Z_.col(i);
      err_ = r1_;
      lur_.solve(err_.data());
      for (int j = 0; j < n_; ++j) sc_(j) = set_.atol + set_.rtol * std::max(std::abs(y_(j)), std::abs(ynew_(j)));
      double err_norm = rms(err_, sc_);
      if (err_norm > 1.0 && (first_ || rejected)) {
        // The first step and retries: one more filter pass removes the estimate's stiff overshoot.
        ytmp_ = y_ + err_;
        if (eval_f(t_, ytmp_, ftmp_)) {
          for (int i = 0; i < 3; ++i) ftmp_ += (tab_.E(i) / h) * Z_.col(i);
          err_ = ftmp_;
          lur_.solve(err_.data());
          err_norm = rms(err_, sc_);
        }
      }
      // The quadratures by the same collocation rule, from the converged stages.
      bool finite = true;
      if (nq_ > 0) {
        for (int i = 0; i < 2 && finite; ++i) {
          ytmp_ = y_ + Z_.col(i);
          finite = eval_g(t_ + tab_.c(i) * h, ytmp_, gtmp_);
          G_.col(i) = gtmp_;
        }
      }
      finite = finite && eval_f(t_ + h, ynew_, fnew_);
      if (finite && nq_ > 0) {
        finite = eval_g(t_ + h, ynew_, gtmp_);
        G_.col(2) = gtmp_;
      }
      if (!finite) {
        h_abs_ = 0.5 * h;
        rejected = true;
        lu_valid_ = false;
        continue;
      }
      if (nq_ > 0) {
        Zq_.noalias() = h * G_ * tab_.A.transpose();
        qnew_ = q_ + Zq_.col(2);
        errq_ = (h / tab_.gamma) * g0_;
        for (int i = 0; i < 3; ++i) errq_ += (h * (tab_.bhat(i) - tab_.b(i))) * G_.col(i);
        double sq = 0.0;
        for (int j = 0; j < nq_; ++j) {
          const double s = set_.atol + set_.rtol * std::max(std::abs(q_(j)), std::abs(qnew_(j)));
          sq += (errq_(j) / s) * (errq_(j) / s);
        }
        err_norm = std::max(err_norm, std::sqrt(sq / nq_));
      }

      const double safety = 0.9 * (2 * kNewtonMaxIter + 1) / (2 * kNewtonMaxIter + iters);
      if (!(err_norm <= 1.0)) {
        ++stats_.failed_steps;
        const double factor = predicted_factor(h, err_norm);
        h_abs_ = h * std::max(kMinFactor, safety * factor);
        rejected = true;
        lu_valid_ = false;
        continue;
      }

      // Accepted.
      const bool recompute_jac = iters > 2 && rate > kJacobianRate;
      double factor = std::clamp(safety * predicted_factor(h, err_norm), kMinFactor, kMaxFactor);
      if (rejected) factor = std::min(1.0, factor);                       // no growth right after a rejection
      if (!recompute_jac && factor >= 1.0 && factor < 1.2) factor = 1.0;  // keep the LU factors
      Qy_.noalias() = Z_ * tab_.P.transpose();
      yold_ = y_;
      if (nq_ > 0) {
        Qq_.noalias() = Zq_ * tab_.P.transpose();
        qold_ = q_;
        q_ = qnew_;
        g0_ = G_.col(2);
      }
      y_ = ynew_;
      f0_ = fnew_;
      h_last_ = h;
      have_old_ = true;
      t_prev_ = t_;
      t_ = to_stop ? t_stop : t_ + h;
      h_old_ = h;
      err_old_ = std::max(1e-2, err_norm);  // RADAU5's floor: a tiny error must not damp the next factor
      if (!to_stop || factor < 1.0) h_abs_ = h * factor;
      if (recompute_jac) jacobian(t_, y_, f0_);
      else jac_current_ = false;
      first_ = false;
      stepped_ = true;
      ++stats_.steps;
      return true;
    }
  }

  double t() const override { return t_; }
  double t_prev() const override { return t_prev_; }

  void interpolate(double t, double* x, double* q) override {
    if (!stepped_) {
      std::copy(y_.data(), y_.data() + n_, x);
      if (q && nq_ > 0) std::copy(q_.data(), q_.data() + nq_, q);
      return;
    }
    t = std::clamp(t, t_prev_, t_);
    if (t == t_) {
      std::copy(y_.data(), y_.data() + n_, x);
      if (q && nq_ > 0) std::copy(q_.data(), q_.data() + nq_, q);
      return;
    }
    const double s = (t - t_prev_) / h_last_;
    const double s1 = s, s2 = s * s, s3 = s2 * s;
    for (int j = 0; j < n_; ++j) x[j] = yold_(j) + s1 * Qy_(j, 0) + s2 * Qy_(j, 1) + s3 * Qy_(j, 2);
    if (q)
      for (int j = 0; j < nq_; ++j) q[j] = qold_(j) + s1 * Qq_(j, 0) + s2 * Qq_(j, 1) + s3 * Qq_(j, 2);
  }

  SolverStats stats() const override { return stats_; }
  const std::string& error() const override { return error_; }

 private:
  static constexpr double kEps = std::numeric_limits<double>::epsilon();

  bool eval_f(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    ++stats_.rhs_evals;
    return sys_.rhs(t, y.data(), f.data()) && f.allFinite();
  }
  bool eval_g(double t, const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    if (nq_ == 0) return true;
    return sys_.quadrature_rhs(t, y.data(), g.data()) && g.allFinite();
  }

  static double rms(const Eigen::VectorXd& v, const Eigen::VectorXd& scale) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < v.size(); ++j) s += (v(j) / scale(j)) * (v(j) / scale(j));
    return std::sqrt(s / static_cast<double>(v.size()));
  }

  // Forward difference quotients around (t, y) with f(t, y) = f; a column whose perturbed
  // evaluation fails is left as zero (the Newton iteration then only converges more slowly).
  void jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f) {
    ytmp_ = y;
    const double srur = std::sqrt(kEps);
    for (int j = 0; j < n_; ++j) {
      const double yj = ytmp_(j);
      const double d = srur * std::max({std::abs(yj), set_.atol / set_.rtol, 1e-5});
      ytmp_(j) = yj + d;
      const double dj = ytmp_(j) - yj;  // the increment as represented
      const int rows = static_cast<int>(J_.rows());
      if (eval_f(t, ytmp_, ftmp_)) J_.col(j) = (ftmp_.tail(rows) - f.tail(rows)) / dj;
      else J_.col(j).setZero();
      ytmp_(j) = yj;
    }
    ++stats_.jacobian_evals;
    jac_current_ = true;
    lu_valid_ = false;
  }

  bool factorize(double h) {
    const bool ok =
        lur_.factor(tab_.gamma / h, J_) && luc_.factor(std::complex<double>(tab_.alpha, -tab_.beta) / h, J_);
    h_lu_ = h;
    lu_valid_ = ok;
    return ok;
  }

  // Simplified Newton on the transformed stages W = T⁻¹Z; false if it diverges, converges too
  // slowly to finish in kNewtonMaxIter iterations, or meets a non-finite right-hand side.
  bool newton(double h, int& iters, double& rate) {
    for (int j = 0; j < n_; ++j) sc_(j) = set_.atol + set_.rtol * std::abs(y_(j));
    const std::complex<double> mc(tab_.alpha / h, -tab_.beta / h);
    const double mr = tab_.gamma / h;
    double dw_old = -1.0;
    for (int k = 0; k < kNewtonMaxIter; ++k) {
      iters = k + 1;
      for (int i = 0; i < 3; ++i) {
        ytmp_ = y_ + Z_.col(i);
        if (!eval_f(t_ + tab_.c(i) * h, ytmp_, ftmp_)) return false;
        F_.col(i) = ftmp_;
      }
      FW_.noalias() = F_ * tab_.TI.transpose();
      r1_ = FW_.col(0) - mr * W_.col(0);
      for (int j = 0; j < n_; ++j)
        rc_(j) = std::complex<double>(FW_(j, 1), FW_(j, 2)) - mc * std::complex<double>(W_(j, 1), W_(j, 2));
      d1_ = r1_;
      lur_.solve(d1_.data());
      dc_ = rc_;
      luc_.solve(dc_.data());
      double s = 0.0;
      for (int j = 0; j < n_; ++j) {
        const double a = d1_(j) / sc_(j), b = dc_(j).real() / sc_(j), c = dc_(j).imag() / sc_(j);
        s += a * a + b * b + c * c;
      }
      const double dw = std::sqrt(s / (3.0 * n_));
      if (!std::isfinite(dw)) return false;
      // Only a diverging iteration is given up before kNewtonMaxIter: Hairer's RADAU5 also gives up
      // one whose predicted error after the remaining iterations is too large, but here the new
      // Jacobian that follows costs 2m right-hand sides, more than the iterations it would save
      // (n = 20 snake: 6193 → 4755 evaluations a run; docs/benchmarks.md, issue 14 goal 1).
      // A correction below 1e-3 of the Newton tolerance is converged even for a contraction as
      // slow as 0.999; its ratio to the last one then measures rounding, not divergence (a
      // starting guess that is already exact, e.g. a state moving linearly).
      const bool negligible = dw <= 1e-3 * newton_tol_;
      if (dw_old >= 0.0) {
        rate = dw / dw_old;
        if (rate >= 1.0 && !negligible) return false;
      }
      W_.col(0) += d1_;
      W_.col(1) += dc_.real();
      W_.col(2) += dc_.imag();
      Z_.noalias() = W_ * tab_.T.transpose();
      if (negligible || (rate > 0.0 && rate < 1.0 && rate / (1.0 - rate) * dw < newton_tol_)) return true;
      dw_old = dw;
    }
    return false;
  }

  // Gustafsson's predictive step-size factor for an error norm err after a step h.
  double predicted_factor(double h, double err) const {
    if (err == 0.0) return kMaxFactor;
    double multiplier = 1.0;
    if (!first_ && err_old_ > 0.0) multiplier = h / h_old_ * std::pow(err_old_ / err, 0.25);
    return std::min(1.0, multiplier) * std::pow(err, -0.25);
  }

  // Hairer, Nørsett & Wanner's starting step (Solving ODEs I, §II.4), for an order-3 estimate.
  double initial_step() {
    for (int j = 0; j < n_; ++j) sc_(j) = set_.atol + set_.rtol * std::abs(y_(j));
    const double d0 = rms(y_, sc_), d1 = rms(f0_, sc_);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    ytmp_ = y_ + h0 * f0_;
    double h1 = std::max(1e-6, h0 * 1e-3);
    if (eval_f(t_ + h0, ytmp_, ftmp_)) {
      ftmp_ -= f0_;
      const double d2 = rms(ftmp_, sc_) / h0;
      h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / std::max(d1, d2), 0.25);
    }
    double h = std::min(100.0 * h0, h1);
    if (set_.max_step_s > 0) h = std::min(h, set_.max_step_s);
    return h;
  }

  OdeSystem& sys_;
  SolverSettings set_;
  const RadauTableau& tab_;
  int n_, nq_;
  Eigen::VectorXd y_, ynew_, f0_, fnew_, ytmp_, ftmp_, sc_, err_, r1_, d1_, yold_;
  int m_ = 0;                                // second-order size, 0: none
  Eigen::MatrixXd Z_, W_, F_, FW_, Qy_, J_;  // J_: the unknown rows of ∂f/∂x (ShiftedLu)
  Eigen::VectorXcd rc_, dc_;
  ShiftedLu<double> lur_;
  ShiftedLu<std::complex<double>> luc_;
  Eigen::VectorXd q_, qnew_, qold_, g0_, gtmp_, errq_;
  Eigen::MatrixXd G_, Zq_, Qq_;
  double t_ = 0.0, t_prev_ = 0.0, h_abs_ = 0.0, h_old_ = 0.0, h_last_ = 0.0, h_lu_ = 0.0, err_old_ = 0.0;
  double newton_tol_ = 1e-4;
  bool ok_ = false, stepped_ = false, first_ = true, have_old_ = false, lu_valid_ = false, jac_current_ = false;
  SolverStats stats_;
  std::string error_;
};

}  // namespace

std::unique_ptr<Integrator> make_radau_integrator(OdeSystem& system, const SolverSettings& settings) {
  return std::make_unique<RadauIntegrator>(system, settings);
}

}  // namespace eelab
