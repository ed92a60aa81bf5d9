#include "models/snake_model.hpp"

#include <cmath>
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
}  // namespace

SnakeWorkspace::SnakeWorkspace(int n)
    : s(n), c(n), s2(n), c2(n), sc(n), td(n), td2(n), tdabs(n), xd(n), yd(n), vrx(n), vry(n), fdx(n), fdy(n),
      tmp1(n), tmp2(n), tmp3(n), a1e(n), a2e(n), r1(n), r2(n), r3(n), r4(n), kr1(n), kr2(n), kr3(n), kr4(n),
      rhs(n), tdd(n), ax(n), ay(n), ktmp(n, n), pss(n, n), psc(n, n), k1kt(n, n), k2kt(n, n), mtheta(n, n),
      lu(n) {}

SnakeModel::SnakeModel(const SnakeParams& params)
    : params_(params), n_(params.links), l_(params.half_length()), m_(params.link_mass_kg),
      J_(params.link_inertia()) {
  if (n_ < 2) throw std::invalid_argument("a snake robot needs at least 2 links");
  A_ = make_A(n_);
  D_ = make_D(n_);
  Dt_ = D_.transpose();
  const Eigen::MatrixXd DDt_inv = (D_ * D_.transpose()).inverse();
  K_ = A_.transpose() * DDt_inv * D_;
  Kt_ = K_.transpose();
  V_ = A_.transpose() * DDt_inv * A_;
  Eigen::MatrixXd map(n_, n_);
  map.topRows(n_ - 1) = D_;
  map.row(n_ - 1).setConstant(1.0 / n_);
  joint_map_.compute(map);
}

void SnakeModel::drag(SnakeWorkspace& ws) const {
  const double vx = params_.current_m_s[0], vy = params_.current_m_s[1];
  const double ct = params_.ct, cn = params_.cn;
  for (int i = 0; i < n_; ++i) {
    const double dx = ws.xd[i] - vx, dy = ws.yd[i] - vy;
    const double vt = ws.c[i] * dx + ws.s[i] * dy;   // tangential relative velocity
    const double vn = -ws.s[i] * dx + ws.c[i] * dy;  // normal relative velocity
    ws.vrx[i] = vt;
    ws.vry[i] = vn;
    const double ft = -ct * (vt + vt * std::abs(vt));  // linear (eq. 6) + quadratic (eq. 7)
    const double fn = -cn * (vn + vn * std::abs(vn));
    ws.fdx[i] = ws.c[i] * ft - ws.s[i] * fn;
    ws.fdy[i] = ws.s[i] * ft + ws.c[i] * fn;
  }
}

void SnakeModel::accelerations(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                               SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc) const {
  const int n = n_;
  const double l = l_, m = m_, mu = params_.mu_n;
  const double vx = params_.current_m_s[0], vy = params_.current_m_s[1];
  const auto theta = x.segment(0, n);
  const double pdx = x[2 * n + 2], pdy = x[2 * n + 3];

  ws.td = x.segment(n + 2, n);
  ws.s = theta.array().sin();
  ws.c = theta.array().cos();
  ws.s2 = ws.s.array().square();
  ws.c2 = ws.c.array().square();
  ws.sc = ws.s.cwiseProduct(ws.c);
  ws.td2 = ws.td.array().square();
  ws.tdabs = ws.td.cwiseAbs();

  // Link CM velocities and drag forces.
  ws.tmp1 = ws.s.cwiseProduct(ws.td);
  ws.xd.noalias() = l * (Kt_ * ws.tmp1);
  ws.xd.array() += pdx;
  ws.tmp1 = ws.c.cwiseProduct(ws.td);
  ws.yd.noalias() = -l * (Kt_ * ws.tmp1);
  ws.yd.array() += pdy;
  drag(ws);

  // M_p (eq. 11).
  const double a11 = n * m + mu * ws.s2.sum(), a12 = -mu * ws.sc.sum(), a22 = n * m + mu * ws.c2.sum();
  const double det = a11 * a22 - a12 * a12;
  const double m11 = a22 / det, m12 = -a12 / det, m21 = m12, m22 = a11 / det;

  // A1 e, A2 e and the rank-one rows of K1, K2.
  ws.tmp1.noalias() = K_ * ws.s2;
  ws.tmp2.noalias() = K_ * ws.sc;
  ws.tmp3.noalias() = K_ * ws.c2;
  ws.a1e = ws.s.cwiseProduct(ws.tmp1) + ws.c.cwiseProduct(ws.tmp2);
  ws.a2e = ws.s.cwiseProduct(ws.tmp2) + ws.c.cwiseProduct(ws.tmp3);
  ws.r1 = m12 * ws.sc - m11 * ws.s2;
  ws.r2 = m22 * ws.sc - m21 * ws.s2;
  ws.r3 = m11 * ws.sc - m12 * ws.c2;
  ws.r4 = m21 * ws.sc - m22 * ws.c2;
  ws.kr1.noalias() = K_ * ws.r1;
  ws.kr2.noalias() = K_ * ws.r2;
  ws.kr3.noalias() = K_ * ws.r3;
  ws.kr4.noalias() = K_ * ws.r4;

  // K S² Kᵀ and K SC Kᵀ; K C² Kᵀ = V − K S² Kᵀ since V = K Kᵀ.
  ws.ktmp.noalias() = K_ * ws.s2.asDiagonal();
  ws.pss.noalias() = ws.ktmp * Kt_;
  ws.ktmp.noalias() = K_ * ws.sc.asDiagonal();
  ws.psc.noalias() = ws.ktmp * Kt_;

  // K1 Kᵀ, K2 Kᵀ and M_θ (eq. 13).
  const double ml2 = m * l * l, l2mu = l * l * mu, diag = J_ + params_.lambda1;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double pss = ws.pss(i, j), psc = ws.psc(i, j), pcc = V_(i, j) - pss;
      const double k1 = ws.s[i] * pss + ws.c[i] * psc + mu * (ws.a1e[i] * ws.kr1[j] - ws.a2e[i] * ws.kr2[j]);
      const double k2 = ws.s[i] * psc + ws.c[i] * pcc - mu * (ws.a1e[i] * ws.kr3[j] - ws.a2e[i] * ws.kr4[j]);
      ws.k1kt(i, j) = k1;
      ws.k2kt(i, j) = k2;
      ws.mtheta(i, j) = ml2 * V_(i, j) * (ws.s[i] * ws.s[j] + ws.c[i] * ws.c[j]) + l2mu * (k1 * ws.s[j] + k2 * ws.c[j]);
    }
    ws.mtheta(j, j) += diag;
  }

  // Right-hand side: Dᵀu − W_θ θ̇² − V_θ θ̇ − Λ3|θ̇|θ̇ − K_Dx f_Dx − K_Dy f_Dy.
  for (int i = 0; i < n; ++i) ws.rhs[i] = (i < n - 1 ? u[i] : 0.0) - (i > 0 ? u[i - 1] : 0.0);
  // W_θ θ̇² (eq. 14)
  ws.tmp1 = ws.c.cwiseProduct(ws.td2);  // C θ̇²
  ws.tmp2 = ws.s.cwiseProduct(ws.td2);  // S θ̇²
  ws.tmp3.noalias() = V_ * ws.tmp1;
  ws.rhs -= ml2 * ws.s.cwiseProduct(ws.tmp3);
  ws.tmp3.noalias() = V_ * ws.tmp2;
  ws.rhs += ml2 * ws.c.cwiseProduct(ws.tmp3);
  ws.rhs.noalias() -= l2mu * (ws.k1kt * ws.tmp1);
  ws.rhs.noalias() += l2mu * (ws.k2kt * ws.tmp2);
  // V_θ θ̇ (eq. 15) and Λ3|θ̇|θ̇
  ws.rhs -= params_.lambda2 * ws.td + params_.lambda3 * ws.tdabs.cwiseProduct(ws.td);
  if (vx != 0.0 || vy != 0.0) {
    // K1 θ̇ and K2 θ̇ without forming K1, K2.
    ws.tmp1 = ws.s2.cwiseProduct(ws.td);
    ws.ax.noalias() = K_ * ws.tmp1;  // K S² θ̇
    ws.tmp1 = ws.sc.cwiseProduct(ws.td);
    ws.ay.noalias() = K_ * ws.tmp1;  // K SC θ̇
    ws.tmp1 = ws.c2.cwiseProduct(ws.td);
    ws.tmp3.noalias() = K_ * ws.tmp1;  // K C² θ̇
    const double r1t = ws.r1.dot(ws.td), r2t = ws.r2.dot(ws.td), r3t = ws.r3.dot(ws.td), r4t = ws.r4.dot(ws.td);
    ws.tmp1 = ws.s.cwiseProduct(ws.ax) + ws.c.cwiseProduct(ws.ay) + mu * (r1t * ws.a1e - r2t * ws.a2e);   // K1 θ̇
    ws.tmp2 = ws.s.cwiseProduct(ws.ay) + ws.c.cwiseProduct(ws.tmp3) - mu * (r3t * ws.a1e - r4t * ws.a2e);  // K2 θ̇
    ws.rhs += l * mu * (vx * ws.tmp2 + vy * ws.tmp1);
  }
  // K_Dx f_Dx + K_Dy f_Dy (eq. 16-17)
  const double fx = ws.fdx.sum(), fy = ws.fdy.sum();
  ws.rhs -= (l * mu * (m11 * fx + m12 * fy)) * ws.a1e - (l * mu * (m21 * fx + m22 * fy)) * ws.a2e;
  ws.tmp1.noalias() = K_ * ws.fdx;
  ws.tmp2.noalias() = K_ * ws.fdy;
  ws.rhs += l * ws.s.cwiseProduct(ws.tmp1) - l * ws.c.cwiseProduct(ws.tmp2);

  ws.lu.compute(ws.mtheta);
  ws.tdd = ws.lu.solve(ws.rhs);

  // CM acceleration (eq. 10).
  ws.tmp1 = ws.c.cwiseProduct(ws.td2) + ws.s.cwiseProduct(ws.tdd);
  ws.ax.noalias() = l * (Kt_ * ws.tmp1);
  ws.tmp1 = ws.s.cwiseProduct(ws.td2) - ws.c.cwiseProduct(ws.tdd);
  ws.ay.noalias() = l * (Kt_ * ws.tmp1);
  const double q1 = mu * (ws.s2.dot(ws.ax) - ws.sc.dot(ws.ay));
  const double q2 = mu * (-ws.sc.dot(ws.ax) + ws.c2.dot(ws.ay));
  const double sct = ws.sc.dot(ws.td), s2t = ws.s2.dot(ws.td), c2t = ws.c2.dot(ws.td);
  const double cx = -mu * (vx * sct + vy * s2t), cy = mu * (vx * c2t + vy * sct);
  const double bx = -q1 - cx + fx, by = -q2 - cy + fy;
  acc.head(n) = ws.tdd;
  acc[n] = m11 * bx + m12 * by;
  acc[n + 1] = m21 * bx + m22 * by;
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
  const double l = l_, mu = params_.mu_n;
  const double vx = params_.current_m_s[0], vy = params_.current_m_s[1];
  const auto theta = x.segment(0, n);
  const auto td = x.segment(n + 2, n);
  const auto tdd = acc.head(n);
  ws.s = theta.array().sin();
  ws.c = theta.array().cos();
  ws.tmp1 = ws.s.cwiseProduct(td);
  ws.xd.noalias() = l * (Kt_ * ws.tmp1);
  ws.xd.array() += x[2 * n + 2];
  ws.tmp1 = ws.c.cwiseProduct(td);
  ws.yd.noalias() = -l * (Kt_ * ws.tmp1);
  ws.yd.array() += x[2 * n + 3];
  drag(ws);
  // link CM accelerations
  ws.tmp1 = ws.c.cwiseProduct(td.cwiseAbs2()) + ws.s.cwiseProduct(tdd);
  ws.ax.noalias() = l * (Kt_ * ws.tmp1);
  ws.ax.array() += acc[n];
  ws.tmp1 = ws.s.cwiseProduct(td.cwiseAbs2()) - ws.c.cwiseProduct(tdd);
  ws.ay.noalias() = l * (Kt_ * ws.tmp1);
  ws.ay.array() += acc[n + 1];
  double power = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = ws.s[i], c = ws.c[i];
    const double fax = -mu * (s * s * ws.ax[i] - s * c * ws.ay[i]) + mu * (s * c * vx + s * s * vy) * td[i];
    const double fay = -mu * (-s * c * ws.ax[i] + c * c * ws.ay[i]) - mu * (c * c * vx + s * c * vy) * td[i];
    const double tau = -params_.lambda1 * tdd[i] - params_.lambda2 * td[i] - params_.lambda3 * std::abs(td[i]) * td[i];
    power -= (fax + ws.fdx[i]) * ws.xd[i] + (fay + ws.fdy[i]) * ws.yd[i] + tau * td[i];
  }
  return power;
}

double SnakeModel::kinetic_energy_rigid(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const {
  link_velocities(x, ws.xd, ws.yd);
  const auto td = x.segment(n_ + 2, n_);
  return 0.5 * m_ * (ws.xd.squaredNorm() + ws.yd.squaredNorm()) + 0.5 * J_ * td.squaredNorm();
}

double SnakeModel::kinetic_energy_added(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const {
  link_velocities(x, ws.xd, ws.yd);
  const auto theta = x.segment(0, n_);
  const auto td = x.segment(n_ + 2, n_);
  double e = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double vn = -std::sin(theta[i]) * ws.xd[i] + std::cos(theta[i]) * ws.yd[i];
    e += vn * vn;
  }
  return 0.5 * params_.mu_n * e + 0.5 * params_.lambda1 * td.squaredNorm();
}

void SnakeModel::link_positions(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> X,
                                Eigen::Ref<Eigen::VectorXd> Y) const {
  const auto theta = x.segment(0, n_);
  X.noalias() = -l_ * (Kt_ * theta.array().cos().matrix());
  X.array() += x[n_];
  Y.noalias() = -l_ * (Kt_ * theta.array().sin().matrix());
  Y.array() += x[n_ + 1];
}

void SnakeModel::link_velocities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> Xd,
                                 Eigen::Ref<Eigen::VectorXd> Yd) const {
  const auto theta = x.segment(0, n_);
  const auto td = x.segment(n_ + 2, n_);
  Xd.noalias() = l_ * (Kt_ * (theta.array().sin() * td.array()).matrix());
  Xd.array() += x[2 * n_ + 2];
  Yd.noalias() = -l_ * (Kt_ * (theta.array().cos() * td.array()).matrix());
  Yd.array() += x[2 * n_ + 3];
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
