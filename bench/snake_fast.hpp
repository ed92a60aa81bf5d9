#pragma once
// EXPERIMENTAL (bench/ only, not used by eelab): the closed-form snake accelerations of
// models/snake_model.cpp reorganised for speed, to measure the optimisations suggested in
// docs/benchmarks.md. Same equations (paper eq. 10-17), same inputs and outputs; the
// benchmarks check it against SnakeModel::accelerations / fluid_power on every run.
//
// What differs from SnakeModel::accelerations:
//  1. K and Kᵀ are never multiplied as dense matrices. From K = Aᵀ(DDᵀ)⁻¹D one has
//     D Kᵀ = A and eᵀKᵀ = 0, so y = Kᵀv is the mean-free prefix sum y_{i+1} = y_i − (v_i + v_{i+1}),
//     and K w is its transpose (a suffix sum of the mean-free w, then Aᵀ). Every K·, Kᵀ· and
//     V· = K(Kᵀ·) product is O(n) instead of a dense O(n²) GEMV.
//  2. K S² Kᵀ and K SC Kᵀ are formed column by column with the O(n) operator (O(n²) instead of
//     two n×n×n GEMMs); K1Kᵀ and K2Kᵀ are never formed: only their products with vectors are
//     needed, and those are O(n) compositions.
//  3. M_θ is symmetric positive definite: only its lower triangle is formed and it is factorised
//     by Cholesky (LLT) instead of partial-pivoting LU (optionally LU, to measure the difference).
//  4. sin θ and cos θ in one loop (one sincos call per link instead of a sin and a cos).
//  5. accelerations_and_fluid_power() returns the fluid power of the same state as a by-product
//     (the link velocities, drag and link accelerations are already there), so the quadrature
//     does not recompute the accelerations.
//  6. Optional compile-time size N (Eigen fixed-size buffers) for the common n.

#include <Eigen/Dense>
#include <cmath>

#include "models/snake_params.hpp"

namespace eelab::bench {

// cholesky: hand-written in-place Cholesky + substitutions (no blocking, no dispatch) for
//           n <= kSmallCholesky, Eigen::LLT (blocked) above, where it is faster;
// eigen_llt: Eigen::LLT always; lu: Eigen::PartialPivLU on the symmetrised matrix (as production).
enum class MassSolver { cholesky, eigen_llt, lu };
constexpr int kSmallCholesky = 32;

struct FastOptions {
  MassSolver solver = MassSolver::cholesky;
  // K S² Kᵀ and K SC Kᵀ: true = both at once, row by row (vectorised across the row, no
  // serial dependency chain); false = column by column with apply_K (serial suffix sums).
  bool batched_products = true;
};

template <int N = Eigen::Dynamic>
class FastSnake {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Arr = Eigen::Array<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;

  explicit FastSnake(const SnakeParams& p, FastOptions opt = {})
      : p_(p), n_(p.links), l_(p.half_length()), m_(p.link_mass_kg), J_(p.link_inertia()), opt_(opt),
        llt_(p.links), lu_(p.links) {
    resize(s_, c_, s2_, c2_, sc_, td_, td2_, xd_, yd_, fdx_, fdy_, t1_, t2_, t3_, w_, a1e_, a2e_, kr1_, kr2_,
           kr3_, kr4_, g1_, g2_, rhs_, tdd_, ax_, ay_, col_, kcol_, sum_s_, sum_c_, suf_s_, suf_c_, bnext_s_,
           bnext_c_);
    kt_.resize(n_, n_);
    v_.resize(n_, n_);
    mth_.resize(n_, n_);
    pss_.resize(n_, n_);
    psc_.resize(n_, n_);
    // Kᵀ and V = K Kᵀ, column by column with the O(n) operators (no dense K is needed).
    for (int j = 0; j < n_; ++j) {
      col_.setZero();
      col_[j] = 1.0;
      apply_K(col_.data(), kcol_.data());  // column j of K = row j of Kᵀ
      for (int i = 0; i < n_; ++i) kt_(j, i) = kcol_[i];
    }
    ktr_ = kt_;
    // V = K Kᵀ: column j = K (Kᵀ e_j) = K (column j of Kᵀ).
    for (int j = 0; j < n_; ++j) {
      apply_K(kt_.col(j).data(), kcol_.data());
      v_.col(j) = kcol_;
    }
  }

  int links() const { return n_; }
  const Mat& Kt() const { return kt_; }
  const Mat& V() const { return v_; }

  // y = Kᵀ v (y mean-free, y_{i+1} = y_i − (v_i + v_{i+1})).
  void apply_Kt(const double* v, double* y) const {
    double z = 0.0, sum = 0.0;
    y[0] = 0.0;
    for (int i = 1; i < n_; ++i) {
      z -= v[i - 1] + v[i];
      y[i] = z;
      sum += z;
    }
    const double mean = sum / n_;
    for (int i = 0; i < n_; ++i) y[i] -= mean;
  }
  // y = K w = Aᵀ b, b_k = −Σ_{i>k} (w_i − w̄), k = 0..n−2.
  void apply_K(const double* w, double* y) const {
    double sum = 0.0;
    for (int i = 0; i < n_; ++i) sum += w[i];
    const double mean = sum / n_;
    double suffix = 0.0, b_next = 0.0;  // b_{n−1} = 0
    for (int k = n_ - 2; k >= 0; --k) {
      suffix += w[k + 1] - mean;
      const double b = -suffix;
      y[k + 1] = b + b_next;
      b_next = b;
    }
    y[0] = b_next;
  }

  // [θ̈ (n); p̈ (2)] for x = [θ; p; θ̇; ṗ] and joint torques u (n−1). With `fluid_power`, also
  // the power delivered to the fluid, as SnakeModel::fluid_power, at the same state.
  void accelerations(const double* x, const double* u, double* acc, double* fluid_power = nullptr) {
    const int n = n_;
    const double l = l_, m = m_, mu = p_.mu_n;
    const double vx = p_.current_m_s[0], vy = p_.current_m_s[1];
    const double pdx = x[2 * n + 2], pdy = x[2 * n + 3];
    for (int i = 0; i < n; ++i) {
      const double th = x[i];
      s_[i] = std::sin(th);
      c_[i] = std::cos(th);
      td_[i] = x[n + 2 + i];
    }
    s2_ = s_ * s_;
    c2_ = c_ * c_;
    sc_ = s_ * c_;
    td2_ = td_ * td_;

    // Link CM velocities and drag.
    t1_ = s_ * td_;
    apply_Kt(t1_.data(), xd_.data());
    xd_ = l * xd_ + pdx;
    t1_ = c_ * td_;
    apply_Kt(t1_.data(), yd_.data());
    yd_ = -l * yd_ + pdy;
    const double ct = p_.ct, cn = p_.cn;
    for (int i = 0; i < n; ++i) {
      const double dx = xd_[i] - vx, dy = yd_[i] - vy;
      const double vt = c_[i] * dx + s_[i] * dy, vn = -s_[i] * dx + c_[i] * dy;
      const double ft = -ct * (vt + vt * std::abs(vt)), fn = -cn * (vn + vn * std::abs(vn));
      fdx_[i] = c_[i] * ft - s_[i] * fn;
      fdy_[i] = s_[i] * ft + c_[i] * fn;
    }

    // M_p⁻¹ (eq. 11).
    const double a11 = n * m + mu * s2_.sum(), a12 = -mu * sc_.sum(), a22 = n * m + mu * c2_.sum();
    const double det = a11 * a22 - a12 * a12;
    const double m11 = a22 / det, m12 = -a12 / det, m21 = m12, m22 = a11 / det;

    // A1 e, A2 e and K r_k.
    apply_K(s2_.data(), t1_.data());
    apply_K(sc_.data(), t2_.data());
    apply_K(c2_.data(), t3_.data());
    a1e_ = s_ * t1_ + c_ * t2_;
    a2e_ = s_ * t2_ + c_ * t3_;
    w_ = m12 * sc_ - m11 * s2_;
    apply_K(w_.data(), kr1_.data());
    w_ = m22 * sc_ - m21 * s2_;
    apply_K(w_.data(), kr2_.data());
    w_ = m11 * sc_ - m12 * c2_;
    apply_K(w_.data(), kr3_.data());
    w_ = m21 * sc_ - m22 * c2_;
    apply_K(w_.data(), kr4_.data());
    g1_ = kr1_ * s_ - kr3_ * c_;
    g2_ = kr2_ * s_ - kr4_ * c_;

    // Pss = K S² Kᵀ and Psc = K SC Kᵀ (symmetric, so row/column order does not matter).
    if (opt_.batched_products)
      products_batched();
    else
      for (int j = 0; j < n; ++j) {  // column j = K (w ∘ Kᵀ e_j)
        col_ = s2_ * kt_.col(j).array();
        apply_K(col_.data(), pss_.col(j).data());
        col_ = sc_ * kt_.col(j).array();
        apply_K(col_.data(), psc_.col(j).data());
      }
    // Lower triangle of M_θ (eq. 13):
    //   M_ij = m l² V_ij (s_i s_j + c_i c_j) + l² µ [s_i (Pss s_j + Psc c_j) + c_i (Psc s_j + Pcc c_j)
    //          + µ (a1e_i g1_j − a2e_i g2_j)],  Pcc = V − Pss.
    const double ml2 = m * l * l, l2mu = l * l * mu, diag = J_ + p_.lambda1;
    for (int j = 0; j < n; ++j) {
      const double sj = s_[j], cj = c_[j], g1 = mu * g1_[j], g2 = mu * g2_[j];
      for (int i = j; i < n; ++i) {
        const double vij = v_(i, j), pss = pss_(i, j), psc = psc_(i, j), pcc = vij - pss;  // all symmetric
        const double inner = s_[i] * (pss * sj + psc * cj) + c_[i] * (psc * sj + pcc * cj) + a1e_[i] * g1 -
                             a2e_[i] * g2;
        mth_(i, j) = ml2 * vij * (s_[i] * sj + c_[i] * cj) + l2mu * inner;
      }
      mth_(j, j) += diag;
    }

    // Right-hand side: Dᵀu − W_θ θ̇² − V_θ θ̇ − Λ3|θ̇|θ̇ − K_Dx f_Dx − K_Dy f_Dy.
    for (int i = 0; i < n; ++i) rhs_[i] = (i < n - 1 ? u[i] : 0.0) - (i > 0 ? u[i - 1] : 0.0);
    // W_θ θ̇²: m l² (−S V C θ̇² + C V S θ̇²) − l² µ (K1Kᵀ Cθ̇² − K2Kᵀ Sθ̇²), with
    //   K1Kᵀ v = S Pss v + C Psc v + µ (a1e (r1·Kᵀv) − a2e (r2·Kᵀv)),  r_k·Kᵀv = (K r_k)·v
    //   K2Kᵀ v = S Psc v + C Pcc v − µ (a1e (r3·Kᵀv) − a2e (r4·Kᵀv)),  P v = K (w ∘ Kᵀ v).
    {
      // v1 = C θ̇², v2 = S θ̇²
      col_ = c_ * td2_;
      kcol_ = s_ * td2_;
      apply_Kt(col_.data(), w_.data());   // Kᵀ v1
      apply_Kt(kcol_.data(), t3_.data()); // Kᵀ v2
      // V v1 = K Kᵀ v1, K(s2 ∘ Kᵀv1) = Pss v1, K(sc ∘ Kᵀ v1) = Psc v1; same for v2.
      apply_K(w_.data(), ax_.data());  // V v1
      t1_ = s2_ * w_;
      apply_K(t1_.data(), ay_.data());  // Pss v1
      t1_ = sc_ * w_;
      apply_K(t1_.data(), tdd_.data());  // Psc v1
      const double k1r1 = kr1_.matrix().dot(col_.matrix()), k1r2 = kr2_.matrix().dot(col_.matrix());
      // K1Kᵀ v1 = S Pss v1 + C Psc v1 + µ(a1e k1r1 − a2e k1r2)
      rhs_ -= ml2 * s_ * ax_ + l2mu * (s_ * ay_ + c_ * tdd_ + mu * (a1e_ * k1r1 - a2e_ * k1r2));
      apply_K(t3_.data(), ax_.data());  // V v2
      t1_ = s2_ * t3_;
      apply_K(t1_.data(), ay_.data());  // Pss v2
      t1_ = sc_ * t3_;
      apply_K(t1_.data(), tdd_.data());  // Psc v2
      const double k2r3 = kr3_.matrix().dot(kcol_.matrix()), k2r4 = kr4_.matrix().dot(kcol_.matrix());
      // K2Kᵀ v2 = S Psc v2 + C (V v2 − Pss v2) − µ(a1e k2r3 − a2e k2r4)
      rhs_ += ml2 * c_ * ax_ + l2mu * (s_ * tdd_ + c_ * (ax_ - ay_) - mu * (a1e_ * k2r3 - a2e_ * k2r4));
    }
    rhs_ -= p_.lambda2 * td_ + p_.lambda3 * td_.abs() * td_;
    if (vx != 0.0 || vy != 0.0) {
      // K1 θ̇ and K2 θ̇ (current terms), as SnakeModel.
      t1_ = s2_ * td_;
      apply_K(t1_.data(), ax_.data());
      t1_ = sc_ * td_;
      apply_K(t1_.data(), ay_.data());
      t1_ = c2_ * td_;
      apply_K(t1_.data(), t3_.data());
      // r_k·θ̇ with r1 = m12 sc − m11 s2 etc.
      const double sct = (sc_ * td_).sum(), s2t = (s2_ * td_).sum(), c2t = (c2_ * td_).sum();
      const double r1t = m12 * sct - m11 * s2t, r2t = m22 * sct - m21 * s2t, r3t = m11 * sct - m12 * c2t,
                   r4t = m21 * sct - m22 * c2t;
      t1_ = s_ * ax_ + c_ * ay_ + mu * (r1t * a1e_ - r2t * a2e_);
      t2_ = s_ * ay_ + c_ * t3_ - mu * (r3t * a1e_ - r4t * a2e_);
      rhs_ += l * mu * (vx * t2_ + vy * t1_);
    }
    const double fx = fdx_.sum(), fy = fdy_.sum();
    rhs_ -= (l * mu * (m11 * fx + m12 * fy)) * a1e_ - (l * mu * (m21 * fx + m22 * fy)) * a2e_;
    apply_K(fdx_.data(), t1_.data());
    apply_K(fdy_.data(), t2_.data());
    rhs_ += l * (s_ * t1_ - c_ * t2_);

    if (opt_.solver == MassSolver::cholesky && n <= kSmallCholesky) {
      cholesky_solve();
    } else if (opt_.solver != MassSolver::lu) {
      llt_.compute(mth_);  // reads the lower triangle only
      tdd_.matrix() = llt_.solve(rhs_.matrix());
    } else {
      mth_.template triangularView<Eigen::StrictlyUpper>() = mth_.transpose();
      lu_.compute(mth_);
      tdd_.matrix() = lu_.solve(rhs_.matrix());
    }

    // CM acceleration (eq. 10).
    t1_ = c_ * td2_ + s_ * tdd_;
    apply_Kt(t1_.data(), ax_.data());
    ax_ *= l;
    t1_ = s_ * td2_ - c_ * tdd_;
    apply_Kt(t1_.data(), ay_.data());
    ay_ *= l;
    const double q1 = mu * ((s2_ * ax_).sum() - (sc_ * ay_).sum());
    const double q2 = mu * (-(sc_ * ax_).sum() + (c2_ * ay_).sum());
    const double sct = (sc_ * td_).sum(), s2t = (s2_ * td_).sum(), c2t = (c2_ * td_).sum();
    const double cx = -mu * (vx * sct + vy * s2t), cy = mu * (vx * c2t + vy * sct);
    const double bx = -q1 - cx + fx, by = -q2 - cy + fy;
    const double pddx = m11 * bx + m12 * by, pddy = m21 * bx + m22 * by;
    for (int i = 0; i < n; ++i) acc[i] = tdd_[i];
    acc[n] = pddx;
    acc[n + 1] = pddy;

    if (fluid_power) {
      // As SnakeModel::fluid_power: link CM accelerations = l Kᵀ(...) + p̈.
      double power = 0.0;
      const double l1 = p_.lambda1, l2 = p_.lambda2, l3 = p_.lambda3;
      for (int i = 0; i < n; ++i) {
        const double s = s_[i], c = c_[i], axi = ax_[i] + pddx, ayi = ay_[i] + pddy, tdi = td_[i];
        const double fax = -mu * (s * s * axi - s * c * ayi) + mu * (s * c * vx + s * s * vy) * tdi;
        const double fay = -mu * (-s * c * axi + c * c * ayi) - mu * (c * c * vx + s * c * vy) * tdi;
        const double tau = -l1 * tdd_[i] - l2 * tdi - l3 * std::abs(tdi) * tdi;
        power -= (fax + fdx_[i]) * xd_[i] + (fay + fdy_[i]) * yd_[i] + tau * tdi;
      }
      *fluid_power = power;
    }
  }

 private:
  // Pss and Psc in one sweep: with Q = W Kᵀ (row k = w_k · row k of Kᵀ), K Q is the suffix sum
  // over the rows of the mean-free Q followed by Aᵀ, applied to whole rows at once.
  void products_batched() {
    const int n = n_;
    double* mean_s = sum_s_.data();
    double* mean_c = sum_c_.data();
    for (int j = 0; j < n; ++j) mean_s[j] = mean_c[j] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double ws = s2_[k] / n, wc = sc_[k] / n;
      const double* row = ktr_.data() + k * n;  // row k of Kᵀ (row-major copy)
      for (int j = 0; j < n; ++j) {
        mean_s[j] += ws * row[j];
        mean_c[j] += wc * row[j];
      }
    }
    double* ss = suf_s_.data();
    double* sc = suf_c_.data();
    double* bs = bnext_s_.data();
    double* bc = bnext_c_.data();
    for (int j = 0; j < n; ++j) ss[j] = sc[j] = bs[j] = bc[j] = 0.0;
    // pss_/psc_ are column-major; by symmetry writing "row" r into column r is the same matrix.
    for (int k = n - 2; k >= 0; --k) {
      const double ws = s2_[k + 1], wc = sc_[k + 1];
      const double* row = ktr_.data() + (k + 1) * n;
      double* outs = pss_.data() + (k + 1) * n;
      double* outc = psc_.data() + (k + 1) * n;
      for (int j = 0; j < n; ++j) {
        ss[j] += ws * row[j] - mean_s[j];
        sc[j] += wc * row[j] - mean_c[j];
        const double b_s = -ss[j], b_c = -sc[j];
        outs[j] = b_s + bs[j];
        outc[j] = b_c + bc[j];
        bs[j] = b_s;
        bc[j] = b_c;
      }
    }
    for (int j = 0; j < n; ++j) {
      pss_.data()[j] = bs[j];
      psc_.data()[j] = bc[j];
    }
  }

  // In-place Cholesky of the lower triangle of mth_ (left-looking, column-major inner loops)
  // and the two triangular solves, rhs_ → tdd_.
  void cholesky_solve() {
    const int n = n_;
    double* L = mth_.data();
    for (int j = 0; j < n; ++j) {
      double* cj = L + j * n;
      for (int k = 0; k < j; ++k) {
        const double* ck = L + k * n;
        const double f = ck[j];
        for (int i = j; i < n; ++i) cj[i] -= ck[i] * f;
      }
      const double inv = 1.0 / std::sqrt(cj[j]);
      cj[j] = inv;  // the diagonal is stored inverted: the solves multiply instead of divide
      for (int i = j + 1; i < n; ++i) cj[i] *= inv;
    }
    double* y = tdd_.data();
    for (int i = 0; i < n; ++i) y[i] = rhs_[i];
    for (int j = 0; j < n; ++j) {  // L y = b
      const double* cj = L + j * n;
      y[j] *= cj[j];
      const double yj = y[j];
      for (int i = j + 1; i < n; ++i) y[i] -= cj[i] * yj;
    }
    for (int j = n - 1; j >= 0; --j) {  // Lᵀ x = y
      const double* cj = L + j * n;
      double acc = y[j];
      for (int i = j + 1; i < n; ++i) acc -= cj[i] * y[i];
      y[j] = acc * cj[j];
    }
  }

  template <class... A>
  void resize(A&... a) {
    (a.resize(n_), ...);
  }

  SnakeParams p_;
  int n_;
  double l_, m_, J_;
  FastOptions opt_;
  Arr s_, c_, s2_, c2_, sc_, td_, td2_, xd_, yd_, fdx_, fdy_, t1_, t2_, t3_, w_, a1e_, a2e_, kr1_, kr2_, kr3_,
      kr4_, g1_, g2_, rhs_, tdd_, ax_, ay_, col_, kcol_, sum_s_, sum_c_, suf_s_, suf_c_, bnext_s_, bnext_c_;
  Eigen::Matrix<double, N, N, (N == 1 ? Eigen::ColMajor : Eigen::RowMajor)> ktr_;  // Kᵀ, row-major
  Mat kt_, v_, mth_, pss_, psc_;
  Eigen::LLT<Mat> llt_;
  Eigen::PartialPivLU<Mat> lu_;
};

}  // namespace eelab::bench
