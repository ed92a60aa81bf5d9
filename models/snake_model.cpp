// The closed-form snake model of models/snake_model.hpp (equations and units there). About 460
// lines, at issue 12's ~450: one model, its O(n) structured products and Cholesky solve kept next
// to the accelerations that use them (one concept: the model's right-hand side).
#include "models/snake_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace eelab {

namespace {
Eigen::MatrixXd make_A(int n) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n - 1, n);
  for (int i = 0; i < n - 1; ++i) A(i, i) = A(i, i + 1) = 1.0;
  return A;
}
Eigen::MatrixXd make_D(int n) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n - 1, n);
  for (int i = 0; i < n - 1; ++i) {
    D(i, i) = 1.0;
    D(i, i + 1) = -1.0;
  }
  return D;
}

// y = Kᵀ v with v_i = v(i): D Kᵀ = A gives y_{i+1} = y_i − (v_i + v_{i+1}), eᵀKᵀ = 0 makes y
// mean-free.
template <class F>
inline void apply_Kt(int n, F v, double* y) {
  double z = 0.0, sum = 0.0, prev = v(0);
  y[0] = 0.0;
  for (int i = 1; i < n; ++i) {
    const double vi = v(i);
    z -= prev + vi;
    prev = vi;
    y[i] = z;
    sum += z;
  }
  const double mean = sum / n;
  for (int i = 0; i < n; ++i) y[i] -= mean;
}

// y = K w = Aᵀ b with b_k = −Σ_{i>k} (w_i − w̄), k = 0..n−2 (the transpose of the above).
inline void apply_K(int n, const double* w, double* y) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += w[i];
  const double mean = sum / n;
  double suffix = 0.0, b_next = 0.0;  // b_{n−1} = 0
  for (int k = n - 2; k >= 0; --k) {
    suffix += w[k + 1] - mean;
    const double b = -suffix;
    y[k + 1] = b + b_next;
    b_next = b;
  }
  y[0] = b_next;
}
}  // namespace

void snake_apply_Kt(int n, const double* v, double* y) {
  apply_Kt(
      n, [v](int i) { return v[i]; }, y);
}
void snake_apply_K(int n, const double* w, double* y) { apply_K(n, w, y); }

bool snake_cholesky_solve(int n, double* L, const double* b, double* x) {
  // Left-looking, column-major inner loops; the diagonal is stored inverted so that the solves
  // multiply instead of divide.
  for (int j = 0; j < n; ++j) {
    double* cj = L + static_cast<std::ptrdiff_t>(j) * n;
    for (int k = 0; k < j; ++k) {
      const double* ck = L + static_cast<std::ptrdiff_t>(k) * n;
      const double f = ck[j];
      for (int i = j; i < n; ++i) cj[i] -= ck[i] * f;
    }
    if (!(cj[j] > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(cj[j]);
    cj[j] = inv;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
  }
  if (x != b)
    for (int i = 0; i < n; ++i) x[i] = b[i];
  for (int j = 0; j < n; ++j) {  // L y = b
    const double* cj = L + static_cast<std::ptrdiff_t>(j) * n;
    x[j] *= cj[j];
    const double xj = x[j];
    for (int i = j + 1; i < n; ++i) x[i] -= cj[i] * xj;
  }
  for (int j = n - 1; j >= 0; --j) {  // Lᵀ x = y
    const double* cj = L + static_cast<std::ptrdiff_t>(j) * n;
    double acc = x[j];
    for (int i = j + 1; i < n; ++i) acc -= cj[i] * x[i];
    x[j] = acc * cj[j];
  }
  return true;
}

SnakeWorkspace::SnakeWorkspace(int n)
    : s(n), c(n), s2(n), c2(n), sc(n), td(n), td2(n), xd(n), yd(n), fdx(n), fdy(n), t1(n), t2(n), t3(n), w(n), a1e(n),
      a2e(n), kr1(n), kr2(n), kr3(n), kr4(n), g1(n), g2(n), rhs(n), tdd(n), ax(n), ay(n), v1(n), v2(n), mean_s(n),
      mean_c(n), suf_s(n), suf_c(n), b_s(n), b_c(n), pss(n, n), psc(n, n), mtheta(n, n), llt(n) {}

SnakeModel::SnakeModel(const SnakeParams& params)
    : params_(params), n_(params.links), l_(params.half_length()), m_(params.link_mass_kg), J_(params.link_inertia()) {
  if (n_ < 2) throw std::invalid_argument("a snake robot needs at least 2 links");
  A_ = make_A(n_);
  D_ = make_D(n_);
  const Eigen::MatrixXd DDt_inv = (D_ * D_.transpose()).inverse();
  K_ = A_.transpose() * DDt_inv * D_;
  V_ = A_.transpose() * DDt_inv * A_;
  Eigen::MatrixXd map(n_, n_);
  map.topRows(n_ - 1) = D_;
  map.row(n_ - 1).setConstant(1.0 / n_);
  joint_map_.compute(map);
}

void SnakeModel::kinematics(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const {
  const int n = n_;
  const double l = l_;
  for (int i = 0; i < n; ++i) {  // one sincos per link
    const double th = x[i];
    ws.s[i] = std::sin(th);
    ws.c[i] = std::cos(th);
    ws.td[i] = x[n + 2 + i];
  }
  // Ẋ = l Kᵀ S θ̇ + ṗx, Ẏ = −l Kᵀ C θ̇ + ṗy
  apply_Kt(
      n, [&ws](int i) { return ws.s[i] * ws.td[i]; }, ws.xd.data());
  ws.xd = l * ws.xd + x[2 * n + 2];
  apply_Kt(
      n, [&ws](int i) { return ws.c[i] * ws.td[i]; }, ws.yd.data());
  ws.yd = -l * ws.yd + x[2 * n + 3];
}

void SnakeModel::drag(SnakeWorkspace& ws) const {
  const double vx = params_.current_m_s[0], vy = params_.current_m_s[1];
  const double ct = params_.ct, cn = params_.cn;
  for (int i = 0; i < n_; ++i) {
    const double dx = ws.xd[i] - vx, dy = ws.yd[i] - vy;
    const double vt = ws.c[i] * dx + ws.s[i] * dy;     // tangential relative velocity
    const double vn = -ws.s[i] * dx + ws.c[i] * dy;    // normal relative velocity
    const double ft = -ct * (vt + vt * std::abs(vt));  // linear (eq. 6) + quadratic (eq. 7)
    const double fn = -cn * (vn + vn * std::abs(vn));
    ws.fdx[i] = ws.c[i] * ft - ws.s[i] * fn;
    ws.fdy[i] = ws.s[i] * ft + ws.c[i] * fn;
  }
}

void SnakeModel::products(SnakeWorkspace& ws) const {
  // Pss = K S² Kᵀ and Psc = K SC Kᵀ in one sweep: with Q = W Kᵀ (row k = w_k · row k of Kᵀ), K Q is
  // the suffix sum over the rows of the mean-free Q followed by Aᵀ (apply_K), applied to whole
  // rows at once (vectorised across the row, no serial chain per column). Row k of Kᵀ is column k
  // of the column-major K_, contiguous.
  const int n = n_;
  const double* Kd = K_.data();
  double* mean_s = ws.mean_s.data();
  double* mean_c = ws.mean_c.data();
  for (int j = 0; j < n; ++j) mean_s[j] = mean_c[j] = 0.0;
  for (int k = 0; k < n; ++k) {
    const double ws2 = ws.s2[k] / n, wsc = ws.sc[k] / n;
    const double* row = Kd + static_cast<std::ptrdiff_t>(k) * n;
    for (int j = 0; j < n; ++j) {
      mean_s[j] += ws2 * row[j];
      mean_c[j] += wsc * row[j];
    }
  }
  double* ss = ws.suf_s.data();
  double* sc = ws.suf_c.data();
  double* bs = ws.b_s.data();
  double* bc = ws.b_c.data();
  for (int j = 0; j < n; ++j) ss[j] = sc[j] = bs[j] = bc[j] = 0.0;
  // pss/psc are column-major; by symmetry writing row r into column r gives the same matrix.
  for (int k = n - 2; k >= 0; --k) {
    const double ws2 = ws.s2[k + 1], wsc = ws.sc[k + 1];
    const double* row = Kd + static_cast<std::ptrdiff_t>(k + 1) * n;
    double* outs = ws.pss.data() + static_cast<std::ptrdiff_t>(k + 1) * n;
    double* outc = ws.psc.data() + static_cast<std::ptrdiff_t>(k + 1) * n;
    for (int j = 0; j < n; ++j) {
      ss[j] += ws2 * row[j] - mean_s[j];
      sc[j] += wsc * row[j] - mean_c[j];
      const double b_s = -ss[j], b_c = -sc[j];
      outs[j] = b_s + bs[j];
      outc[j] = b_c + bc[j];
      bs[j] = b_s;
      bc[j] = b_c;
    }
  }
  for (int j = 0; j < n; ++j) {
    ws.pss.data()[j] = bs[j];
    ws.psc.data()[j] = bc[j];
  }
}

void SnakeModel::solve_mass(SnakeWorkspace& ws) const {
  const int n = n_;
  if (n <= kSmallCholesky) {
    if (!snake_cholesky_solve(n, ws.mtheta.data(), ws.rhs.data(), ws.tdd.data()))
      ws.tdd.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else {
    ws.llt.compute(ws.mtheta);  // reads the lower triangle only
    if (ws.llt.info() != Eigen::Success) ws.tdd.setConstant(std::numeric_limits<double>::quiet_NaN());
    else ws.tdd.matrix() = ws.llt.solve(ws.rhs.matrix());
  }
}

void SnakeModel::accelerations(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                               SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc) const {
  accelerations_impl(x, u, ws, acc, false);
}

double SnakeModel::accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 const Eigen::Ref<const Eigen::VectorXd>& u, SnakeWorkspace& ws,
                                                 Eigen::Ref<Eigen::VectorXd> acc) const {
  return accelerations_impl(x, u, ws, acc, true);
}

double SnakeModel::accelerations_impl(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u, SnakeWorkspace& ws,
                                      Eigen::Ref<Eigen::VectorXd> acc, bool with_fluid_power) const {
  const int n = n_;
  const double l = l_, m = m_, mu = params_.mu_n;
  const double vx = params_.current_m_s[0], vy = params_.current_m_s[1];

  // sin, cos, θ̇, link CM velocities and drag forces.
  kinematics(x, ws);
  ws.s2 = ws.s * ws.s;
  ws.c2 = ws.c * ws.c;
  ws.sc = ws.s * ws.c;
  ws.td2 = ws.td * ws.td;
  drag(ws);

  // M_p (eq. 11).
  const double a11 = n * m + mu * ws.s2.sum(), a12 = -mu * ws.sc.sum(), a22 = n * m + mu * ws.c2.sum();
  const double det = a11 * a22 - a12 * a12;
  const double m11 = a22 / det, m12 = -a12 / det, m21 = m12, m22 = a11 / det;

  // A1 e = S K S² e + C K SC e, A2 e = S K SC e + C K C² e, and K r_k for the rank-one rows of K1, K2:
  //   r1 = m12 SC − m11 S², r2 = m22 SC − m21 S², r3 = m11 SC − m12 C², r4 = m21 SC − m22 C².
  apply_K(n, ws.s2.data(), ws.t1.data());
  apply_K(n, ws.sc.data(), ws.t2.data());
  apply_K(n, ws.c2.data(), ws.t3.data());
  ws.a1e = ws.s * ws.t1 + ws.c * ws.t2;
  ws.a2e = ws.s * ws.t2 + ws.c * ws.t3;
  ws.w = m12 * ws.sc - m11 * ws.s2;
  apply_K(n, ws.w.data(), ws.kr1.data());
  ws.w = m22 * ws.sc - m21 * ws.s2;
  apply_K(n, ws.w.data(), ws.kr2.data());
  ws.w = m11 * ws.sc - m12 * ws.c2;
  apply_K(n, ws.w.data(), ws.kr3.data());
  ws.w = m21 * ws.sc - m22 * ws.c2;
  apply_K(n, ws.w.data(), ws.kr4.data());
  // (K1 Kᵀ)_ij = s_i Pss_ij + c_i Psc_ij + µ (a1e_i (K r1)_j − a2e_i (K r2)_j), likewise K2 Kᵀ, so
  // that Σ_j (K1Kᵀ S + K2Kᵀ C)_ij contains µ (a1e_i g1_j − a2e_i g2_j) with g1, g2 below.
  ws.g1 = ws.kr1 * ws.s - ws.kr3 * ws.c;
  ws.g2 = ws.kr2 * ws.s - ws.kr4 * ws.c;

  // K S² Kᵀ and K SC Kᵀ; K C² Kᵀ = V − K S² Kᵀ since V = K Kᵀ.
  products(ws);

  // Lower triangle of M_θ (eq. 13), symmetric positive definite:
  //   M_ij = m l² V_ij (s_i s_j + c_i c_j) + l² µ [s_i (Pss s_j + Psc c_j) + c_i (Psc s_j + Pcc c_j)
  //          + µ (a1e_i g1_j − a2e_i g2_j)] + (J + λ1) δ_ij,  Pcc = V − Pss.
  const double ml2 = m * l * l, l2mu = l * l * mu, diag = J_ + params_.lambda1;
  for (int j = 0; j < n; ++j) {
    const double sj = ws.s[j], cj = ws.c[j], g1 = mu * ws.g1[j], g2 = mu * ws.g2[j];
    for (int i = j; i < n; ++i) {
      const double vij = V_(i, j), pss = ws.pss(i, j), psc = ws.psc(i, j), pcc = vij - pss;
      const double inner =
          ws.s[i] * (pss * sj + psc * cj) + ws.c[i] * (psc * sj + pcc * cj) + ws.a1e[i] * g1 - ws.a2e[i] * g2;
      ws.mtheta(i, j) = ml2 * vij * (ws.s[i] * sj + ws.c[i] * cj) + l2mu * inner;
    }
    ws.mtheta(j, j) += diag;
  }

  // Right-hand side: Dᵀu − W_θ θ̇² − V_θ θ̇ − Λ3|θ̇|θ̇ − K_Dx f_Dx − K_Dy f_Dy.
  for (int i = 0; i < n; ++i) ws.rhs[i] = (i < n - 1 ? u[i] : 0.0) - (i > 0 ? u[i - 1] : 0.0);
  // W_θ θ̇² (eq. 14) = m l² (S V C θ̇² − C V S θ̇²) + l² µ (K1Kᵀ Cθ̇² − K2Kᵀ Sθ̇²), with, for any v,
  //   K1Kᵀ v = S Pss v + C Psc v + µ (a1e (Kr1·v) − a2e (Kr2·v)),
  //   K2Kᵀ v = S Psc v + C Pcc v − µ (a1e (Kr3·v) − a2e (Kr4·v)),  P v = K (w ∘ Kᵀ v), V v = K Kᵀ v.
  {
    ws.v1 = ws.c * ws.td2;  // C θ̇²
    ws.v2 = ws.s * ws.td2;  // S θ̇²
    double* kv = ws.w.data();
    apply_Kt(
        n, [&ws](int i) { return ws.v1[i]; }, kv);  // Kᵀ v1
    apply_K(n, kv, ws.ax.data());                   // V v1
    ws.t1 = ws.s2 * ws.w;
    apply_K(n, ws.t1.data(), ws.ay.data());  // Pss v1
    ws.t1 = ws.sc * ws.w;
    apply_K(n, ws.t1.data(), ws.tdd.data());  // Psc v1
    const double k1r1 = (ws.kr1 * ws.v1).sum(), k1r2 = (ws.kr2 * ws.v1).sum();
    ws.rhs -= ml2 * ws.s * ws.ax + l2mu * (ws.s * ws.ay + ws.c * ws.tdd + mu * (ws.a1e * k1r1 - ws.a2e * k1r2));
    apply_Kt(
        n, [&ws](int i) { return ws.v2[i]; }, kv);  // Kᵀ v2
    apply_K(n, kv, ws.ax.data());                   // V v2
    ws.t1 = ws.s2 * ws.w;
    apply_K(n, ws.t1.data(), ws.ay.data());  // Pss v2
    ws.t1 = ws.sc * ws.w;
    apply_K(n, ws.t1.data(), ws.tdd.data());  // Psc v2
    const double k2r3 = (ws.kr3 * ws.v2).sum(), k2r4 = (ws.kr4 * ws.v2).sum();
    ws.rhs +=
        ml2 * ws.c * ws.ax + l2mu * (ws.s * ws.tdd + ws.c * (ws.ax - ws.ay) - mu * (ws.a1e * k2r3 - ws.a2e * k2r4));
  }
  // V_θ θ̇ (eq. 15) and Λ3|θ̇|θ̇
  ws.rhs -= params_.lambda2 * ws.td + params_.lambda3 * ws.td.abs() * ws.td;
  const double sct = (ws.sc * ws.td).sum(), s2t = (ws.s2 * ws.td).sum(), c2t = (ws.c2 * ws.td).sum();
  if (vx != 0.0 || vy != 0.0) {
    // K1 θ̇ and K2 θ̇ without forming K1, K2 (current terms of V_θ).
    ws.t1 = ws.s2 * ws.td;
    apply_K(n, ws.t1.data(), ws.ax.data());  // K S² θ̇
    ws.t1 = ws.sc * ws.td;
    apply_K(n, ws.t1.data(), ws.ay.data());  // K SC θ̇
    ws.t1 = ws.c2 * ws.td;
    apply_K(n, ws.t1.data(), ws.t3.data());  // K C² θ̇
    const double r1t = m12 * sct - m11 * s2t, r2t = m22 * sct - m21 * s2t, r3t = m11 * sct - m12 * c2t,
                 r4t = m21 * sct - m22 * c2t;
    ws.t1 = ws.s * ws.ax + ws.c * ws.ay + mu * (r1t * ws.a1e - r2t * ws.a2e);  // K1 θ̇
    ws.t2 = ws.s * ws.ay + ws.c * ws.t3 - mu * (r3t * ws.a1e - r4t * ws.a2e);  // K2 θ̇
    ws.rhs += l * mu * (vx * ws.t2 + vy * ws.t1);
  }
  // K_Dx f_Dx + K_Dy f_Dy (eq. 16-17)
  const double fx = ws.fdx.sum(), fy = ws.fdy.sum();
  ws.rhs -= (l * mu * (m11 * fx + m12 * fy)) * ws.a1e - (l * mu * (m21 * fx + m22 * fy)) * ws.a2e;
  apply_K(n, ws.fdx.data(), ws.t1.data());
  apply_K(n, ws.fdy.data(), ws.t2.data());
  ws.rhs += l * (ws.s * ws.t1 - ws.c * ws.t2);

  solve_mass(ws);  // θ̈

  // CM acceleration (eq. 10); ax, ay = l Kᵀ(C θ̇² + S θ̈), l Kᵀ(S θ̇² − C θ̈) (link accelerations − p̈).
  apply_Kt(
      n, [&ws](int i) { return ws.c[i] * ws.td2[i] + ws.s[i] * ws.tdd[i]; }, ws.ax.data());
  ws.ax *= l;
  apply_Kt(
      n, [&ws](int i) { return ws.s[i] * ws.td2[i] - ws.c[i] * ws.tdd[i]; }, ws.ay.data());
  ws.ay *= l;
  const double q1 = mu * ((ws.s2 * ws.ax).sum() - (ws.sc * ws.ay).sum());
  const double q2 = mu * (-(ws.sc * ws.ax).sum() + (ws.c2 * ws.ay).sum());
  const double cx = -mu * (vx * sct + vy * s2t), cy = mu * (vx * c2t + vy * sct);
  const double bx = -q1 - cx + fx, by = -q2 - cy + fy;
  const double pddx = m11 * bx + m12 * by, pddy = m21 * bx + m22 * by;
  for (int i = 0; i < n; ++i) acc[i] = ws.tdd[i];
  acc[n] = pddx;
  acc[n + 1] = pddy;
  if (!with_fluid_power) return 0.0;

  // As fluid_power(x, acc): link CM accelerations = (ax, ay) + p̈.
  return fluid_power_of(ws, pddx, pddy);
}

double SnakeModel::fluid_power_of(const SnakeWorkspace& ws, double pddx, double pddy) const {
  const int n = n_;
  const double mu = params_.mu_n, vx = params_.current_m_s[0], vy = params_.current_m_s[1];
  const double l1 = params_.lambda1, l2 = params_.lambda2, l3 = params_.lambda3;
  double power = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = ws.s[i], c = ws.c[i], axi = ws.ax[i] + pddx, ayi = ws.ay[i] + pddy, tdi = ws.td[i];
    const double fax = -mu * (s * s * axi - s * c * ayi) + mu * (s * c * vx + s * s * vy) * tdi;
    const double fay = -mu * (-s * c * axi + c * c * ayi) - mu * (c * c * vx + s * c * vy) * tdi;
    const double tau = -l1 * ws.tdd[i] - l2 * tdi - l3 * std::abs(tdi) * tdi;
    power -= (fax + ws.fdx[i]) * ws.xd[i] + (fay + ws.fdy[i]) * ws.yd[i] + tau * tdi;
  }
  return power;
}

void SnakeModel::derivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                            SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> xdot) const {
  const int n = n_;
  xdot.head(n + 2) = x.segment(n + 2, n + 2);
  accelerations(x, u, ws, xdot.segment(n + 2, n + 2));
}

double SnakeModel::fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& acc,
                               SnakeWorkspace& ws) const {
  const int n = n_;
  const double l = l_;
  kinematics(x, ws);
  drag(ws);
  for (int i = 0; i < n; ++i) ws.tdd[i] = acc[i];
  const double pddx = acc[n], pddy = acc[n + 1];
  // link CM accelerations − p̈: l Kᵀ(C θ̇² + S θ̈), l Kᵀ(S θ̇² − C θ̈)
  apply_Kt(
      n, [&ws](int i) { return ws.c[i] * (ws.td[i] * ws.td[i]) + ws.s[i] * ws.tdd[i]; }, ws.ax.data());
  ws.ax *= l;
  apply_Kt(
      n, [&ws](int i) { return ws.s[i] * (ws.td[i] * ws.td[i]) - ws.c[i] * ws.tdd[i]; }, ws.ay.data());
  ws.ay *= l;
  return fluid_power_of(ws, pddx, pddy);
}

double SnakeModel::kinetic_energy_rigid(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const {
  kinematics(x, ws);
  return 0.5 * m_ * (ws.xd.square().sum() + ws.yd.square().sum()) + 0.5 * J_ * ws.td.square().sum();
}

double SnakeModel::kinetic_energy_added(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const {
  kinematics(x, ws);
  const double e = (-ws.s * ws.xd + ws.c * ws.yd).square().sum();  // normal link velocities
  return 0.5 * params_.mu_n * e + 0.5 * params_.lambda1 * ws.td.square().sum();
}

void SnakeModel::link_positions(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> X,
                                Eigen::Ref<Eigen::VectorXd> Y) const {
  // X = −l Kᵀ cos θ + px, Y = −l Kᵀ sin θ + py
  const int n = n_;
  apply_Kt(
      n, [&x](int i) { return std::cos(x[i]); }, X.data());
  apply_Kt(
      n, [&x](int i) { return std::sin(x[i]); }, Y.data());
  X = -l_ * X;
  X.array() += x[n];
  Y = -l_ * Y;
  Y.array() += x[n + 1];
}

void SnakeModel::link_velocities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> Xd,
                                 Eigen::Ref<Eigen::VectorXd> Yd) const {
  // Ẋ = l Kᵀ S θ̇ + ṗx, Ẏ = −l Kᵀ C θ̇ + ṗy
  const int n = n_;
  apply_Kt(
      n, [&x, n](int i) { return std::sin(x[i]) * x[n + 2 + i]; }, Xd.data());
  apply_Kt(
      n, [&x, n](int i) { return std::cos(x[i]) * x[n + 2 + i]; }, Yd.data());
  Xd = l_ * Xd;
  Xd.array() += x[2 * n + 2];
  Yd = -l_ * Yd;
  Yd.array() += x[2 * n + 3];
}

void SnakeModel::joints(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> phi,
                        Eigen::Ref<Eigen::VectorXd> phi_dot) const {
  for (int i = 0; i < n_ - 1; ++i) {
    phi[i] = x[i] - x[i + 1];
    phi_dot[i] = x[n_ + 2 + i] - x[n_ + 3 + i];
  }
}

double SnakeModel::heading(const Eigen::Ref<const Eigen::VectorXd>& x) const { return x.segment(0, n_).mean(); }

double SnakeModel::forward_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const double h = heading(x);
  return x[2 * n_ + 2] * std::cos(h) + x[2 * n_ + 3] * std::sin(h);
}

Eigen::VectorXd SnakeModel::state_from_joints(const Eigen::VectorXd& phi, const Eigen::VectorXd& phi_dot,
                                              double heading, double heading_rate, const Eigen::Vector2d& p,
                                              const Eigen::Vector2d& p_dot) const {
  Eigen::VectorXd b(n_), x(2 * n_ + 4);
  b.head(n_ - 1) = phi;
  b[n_ - 1] = heading;
  x.segment(0, n_) = joint_map_.solve(b);
  b.head(n_ - 1) = phi_dot;
  b[n_ - 1] = heading_rate;
  x.segment(n_ + 2, n_) = joint_map_.solve(b);
  x.segment(n_, 2) = p;
  x.segment(2 * n_ + 2, 2) = p_dot;
  return x;
}

}  // namespace eelab
