#pragma once
// The linear systems of radau's Newton iteration, (μI − J) x = r, for one shift μ (γ/h, real, or
// (α − iβ)/h, complex; sim/radau_integrator.hpp), factorised once per (J, μ) and solved many times.
// Jr holds the rows of J = ∂f/∂x that are not known: all n (m = 0), or with a second-order
// structure (OdeSystem::second_order_size m: x = [q; v], q̇ = v, so J = [[0, I], [Jq, Jv]]) the
// bottom m rows, as the m × 2m matrix [Jq Jv]. Then the top block is eliminated:
//   x_v = (μI − Jv − Jq/μ)⁻¹ (r_v + Jq r_q / μ),   x_q = (r_q + x_v) / μ,
// an m×m LU instead of 2m×2m (8× fewer flops to factorise, 4× fewer to solve).
// LU with partial pivoting from sim/dense_lu.hpp. Nothing is allocated after resize().

#include <Eigen/Dense>

#include "sim/dense_lu.hpp"

namespace eelab {

template <class S>
class ShiftedLu {
 public:
  // n: the state size; m: the second-order size (0: none; else 2m = n).
  void resize(int n, int m) {
    m_ = m, k_ = m > 0 ? m : n;
    a_.resize(k_, k_);
    piv_.resize(k_);
    t_.resize(k_);
  }
  // Factorises for μ with Jr (n × n, or m × 2m); false for a singular matrix. Jr must outlive
  // the solves (it is read again by solve()).
  bool factor(S mu, const Eigen::MatrixXd& Jr) {
    jr_ = &Jr;
    inv_mu_ = S(1) / mu;
    if (m_ == 0) a_ = -Jr.cast<S>();
    else a_ = -Jr.rightCols(m_).cast<S>() - Jr.leftCols(m_).cast<S>() * inv_mu_;
    a_.diagonal().array() += mu;
    return dense_lu_factor(a_.data(), k_, piv_.data()) == 0;
  }
  // x ← (μI − J)⁻¹ x, in place (n entries).
  void solve(S* x) {
    if (m_ == 0) {
      dense_lu_solve(a_.data(), k_, piv_.data(), x);
      return;
    }
    const Eigen::MatrixXd& J = *jr_;
    S* xq = x;
    S* xv = x + m_;
    for (int i = 0; i < m_; ++i) t_(i) = xv[i];
    for (int k = 0; k < m_; ++k) {
      const S c = xq[k] * inv_mu_;
      for (int i = 0; i < m_; ++i) t_(i) += J(i, k) * c;
    }
    dense_lu_solve(a_.data(), k_, piv_.data(), t_.data());
    for (int i = 0; i < m_; ++i) {
      xv[i] = t_(i);
      xq[i] = (xq[i] + t_(i)) * inv_mu_;
    }
  }

 private:
  int m_ = 0, k_ = 0;
  S inv_mu_{};
  const Eigen::MatrixXd* jr_ = nullptr;
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> a_;
  Eigen::VectorXi piv_;
  Eigen::Matrix<S, Eigen::Dynamic, 1> t_;
};

}  // namespace eelab
