#include "models/snake_articulated.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace eelab {

SnakeArticulatedWorkspace::SnakeArticulatedWorkspace(int n) : links(static_cast<std::size_t>(n > 0 ? n : 0)) {}

SnakeArticulated::SnakeArticulated(const SnakeParams& params)
    : params_(params), n_(params.links), l_(params.half_length()), m_(params.link_mass_kg),
      rot_inertia_(params.link_inertia() + params.lambda1) {
  if (n_ < 2) throw std::invalid_argument("a snake robot needs at least 2 links");
}

void SnakeArticulated::velocities_and_drag(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           SnakeArticulatedWorkspace& ws) const {
  // CM velocities from the tail: v_{k+1} = v_k + l (n̂_k θ̇_k + n̂_{k+1} θ̇_{k+1}); the mean of the
  // v_k is ṗ (p is the mean of the link CMs, equal masses), which fixes v_0.
  const int n = n_;
  const double l = l_;
  auto* L = ws.links.data();
  double wx = 0.0, wy = 0.0, sx = 0.0, sy = 0.0;
  for (int k = 0; k < n; ++k) {
    const double th = x[k];
    L[k].s = std::sin(th);
    L[k].c = std::cos(th);
    L[k].td = x[n + 2 + k];
    if (k > 0) {
      wx -= l * (L[k - 1].s * L[k - 1].td + L[k].s * L[k].td);
      wy += l * (L[k - 1].c * L[k - 1].td + L[k].c * L[k].td);
    }
    L[k].vx = wx;
    L[k].vy = wy;
    sx += wx;
    sy += wy;
  }
  const double ox = x[2 * n + 2] - sx / n, oy = x[2 * n + 3] - sy / n;
  const double vcx = params_.current_m_s[0], vcy = params_.current_m_s[1], ct = params_.ct, cn = params_.cn;
  for (int k = 0; k < n; ++k) {
    auto& q = L[k];
    q.vx += ox;
    q.vy += oy;
    const double dx = q.vx - vcx, dy = q.vy - vcy;
    const double vt = q.c * dx + q.s * dy, vn = -q.s * dx + q.c * dy;  // relative, tangential / normal
    const double ft = -ct * (vt + vt * std::abs(vt)), fn = -cn * (vn + vn * std::abs(vn));  // eq. 6-7
    q.fdx = q.c * ft - q.s * fn;
    q.fdy = q.s * ft + q.c * fn;
  }
}

void SnakeArticulated::accelerations(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& u, SnakeArticulatedWorkspace& ws,
                                     Eigen::Ref<Eigen::VectorXd> acc) const {
  evaluate(x, u, ws, acc, false);
}

double SnakeArticulated::accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                                       SnakeArticulatedWorkspace& ws,
                                                       Eigen::Ref<Eigen::VectorXd> acc) const {
  return evaluate(x, u, ws, acc, true);
}

double SnakeArticulated::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& u, SnakeArticulatedWorkspace& ws,
                                  Eigen::Ref<Eigen::VectorXd> acc, bool with_fluid_power) const {
  const int n = n_;
  const double l = l_, m = m_, mu = params_.mu_n, jt = rot_inertia_;
  const double l2 = params_.lambda2, l3 = params_.lambda3;
  const double vcx = params_.current_m_s[0], vcy = params_.current_m_s[1];
  velocities_and_drag(x, ws);
  auto* L = ws.links.data();

  // External force of link k at its CM (fluid torque without λ1; drag + current term of f_A),
  // minus sign included: the leaf's (and every link's own) contribution to p^A is −f^e.
  auto minus_external = [&](const SnakeArticulatedWorkspace::Link& q, double* out) {
    const double tv = (q.c * vcx + q.s * vcy) * q.td;  // (t̂·V_c) θ̇
    out[0] = l2 * q.td + l3 * std::abs(q.td) * q.td;
    out[1] = -(q.fdx + mu * q.s * tv);
    out[2] = -(q.fdy - mu * q.c * tv);
  };
  // Own spatial inertia of link k added to its articulated inertia.
  auto add_inertia = [&](const SnakeArticulatedWorkspace::Link& q, double* ia) {
    ia[0] += jt;
    ia[3] += m + mu * q.s * q.s;
    ia[4] -= mu * q.s * q.c;
    ia[5] += m + mu * q.c * q.c;
  };

  {  // the head: I^A = I, p^A = −f^e
    auto& h = L[n - 1];
    for (double& v : h.ia) v = 0.0;
    add_inertia(h, h.ia);
    minus_external(h, h.pa);
  }
  // Backward pass: fold link j = k+1 (with everything ahead of it) into link k.
  for (int k = n - 2; k >= 0; --k) {
    auto& p = L[k];
    auto& q = L[k + 1];
    const double* A = q.ia;
    const double sx = -l * q.s, sy = l * q.c;  // s_j = (1, l n̂_j)
    q.u[0] = A[0] + A[1] * sx + A[2] * sy;
    q.u[1] = A[1] + A[3] * sx + A[4] * sy;
    q.u[2] = A[2] + A[4] * sx + A[5] * sy;
    const double d = q.u[0] + sx * q.u[1] + sy * q.u[2];
    const double di = 1.0 / d;
    q.d_inv = di;
    q.qbar = -u[k] - (q.pa[0] + sx * q.pa[1] + sy * q.pa[2]);
    const double* U = q.u;
    // I^a = I^A − U Uᵀ / d
    const double b00 = A[0] - U[0] * U[0] * di, b01 = A[1] - U[0] * U[1] * di, b02 = A[2] - U[0] * U[2] * di;
    const double b11 = A[3] - U[1] * U[1] * di, b12 = A[4] - U[1] * U[2] * di, b22 = A[5] - U[2] * U[2] * di;
    // centripetal b_j and the shift ρ = ẑ × l (t̂_k + t̂_j)
    const double wk = p.td * p.td, wj = q.td * q.td;
    q.bx = -l * (wk * p.c + wj * q.c);
    q.by = -l * (wk * p.s + wj * q.s);
    q.rx = -l * (p.s + q.s);
    q.ry = l * (p.c + q.c);
    // p^a = p^A + I^a b + U qbar / d
    const double g = q.qbar * di;
    const double pa0 = q.pa[0] + b01 * q.bx + b02 * q.by + U[0] * g;
    const double pa1 = q.pa[1] + b11 * q.bx + b12 * q.by + U[1] * g;
    const double pa2 = q.pa[2] + b12 * q.bx + b22 * q.by + U[2] * g;
    // Xᵀ I^a X and Xᵀ p^a (X: (θ̈, a) ↦ (θ̈, a + θ̈ ρ))
    const double rx = q.rx, ry = q.ry;
    const double gr0 = b11 * rx + b12 * ry, gr1 = b12 * rx + b22 * ry;  // Γ ρ
    p.ia[0] = b00 + 2.0 * (b01 * rx + b02 * ry) + rx * gr0 + ry * gr1;
    p.ia[1] = b01 + gr0;
    p.ia[2] = b02 + gr1;
    p.ia[3] = b11;
    p.ia[4] = b12;
    p.ia[5] = b22;
    add_inertia(p, p.ia);
    minus_external(p, p.pa);
    p.pa[0] += pa0 + rx * pa1 + ry * pa2;
    p.pa[1] += pa1;
    p.pa[2] += pa2;
  }

  // The tail, a free body: I^A_0 a_0 = −p^A_0 (3×3 SPD; LDLᵀ).
  {
    auto& t = L[0];
    const double* A = t.ia;
    const double d0 = A[0];
    const double l10 = A[1] / d0, l20 = A[2] / d0;
    const double d1 = A[3] - l10 * A[1];
    const double l21 = (A[4] - l20 * A[1]) / d1;
    const double d2 = A[5] - l20 * A[2] - l21 * l21 * d1;
    if (!(d0 > 0.0 && d1 > 0.0 && d2 > 0.0)) {
      acc.setConstant(std::numeric_limits<double>::quiet_NaN());
      return std::numeric_limits<double>::quiet_NaN();
    }
    const double y0 = -t.pa[0], y1 = -t.pa[1] - l10 * y0, y2 = -t.pa[2] - l20 * y0 - l21 * y1;
    t.acc[2] = y2 / d2;
    t.acc[1] = y1 / d1 - l21 * t.acc[2];
    t.acc[0] = y0 / d0 - l10 * t.acc[1] - l20 * t.acc[2];
  }
  // Forward pass: joint accelerations and link accelerations, tail to head.
  double sum_ax = L[0].acc[1], sum_ay = L[0].acc[2];
  for (int j = 1; j < n; ++j) {
    const auto& p = L[j - 1];
    auto& q = L[j];
    const double a0 = p.acc[0], a1 = p.acc[1] + q.rx * a0 + q.bx, a2 = p.acc[2] + q.ry * a0 + q.by;
    const double qdd = (q.qbar - (q.u[0] * a0 + q.u[1] * a1 + q.u[2] * a2)) * q.d_inv;
    q.acc[0] = a0 + qdd;
    q.acc[1] = a1 - l * q.s * qdd;
    q.acc[2] = a2 + l * q.c * qdd;
    sum_ax += q.acc[1];
    sum_ay += q.acc[2];
  }
  for (int k = 0; k < n; ++k) acc[k] = L[k].acc[0];
  acc[n] = sum_ax / n;
  acc[n + 1] = sum_ay / n;
  if (!with_fluid_power) return 0.0;

  // −Σ (f_A + f_D)·v − Σ τ θ̇ with f_A = −µn n̂ (n̂·a) − µn n̂ (t̂·V_c) θ̇, τ = −λ1 θ̈ − λ2 θ̇ − λ3|θ̇|θ̇.
  const double l1 = params_.lambda1;
  double power = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto& q = L[k];
    const double na = -q.s * q.acc[1] + q.c * q.acc[2];
    const double tv = (q.c * vcx + q.s * vcy) * q.td;
    const double fx = mu * q.s * (na + tv) + q.fdx, fy = -mu * q.c * (na + tv) + q.fdy;
    const double tau = -l1 * q.acc[0] - l2 * q.td - l3 * std::abs(q.td) * q.td;
    power -= fx * q.vx + fy * q.vy + tau * q.td;
  }
  return power;
}

}  // namespace eelab
