#include "models/snake_newton_euler.hpp"

namespace eelab {

Eigen::VectorXd newton_euler_accelerations(const SnakeParams& P, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const int n = P.links;
  const double l = P.half_length(), m = P.link_mass_kg, J = P.link_inertia(), mu = P.mu_n;
  const double vx = P.current_m_s[0], vy = P.current_m_s[1];

  MatrixXd A = MatrixXd::Zero(n - 1, n), D = MatrixXd::Zero(n - 1, n);
  for (int i = 0; i < n - 1; ++i) {
    A(i, i) = A(i, i + 1) = 1.0;
    D(i, i) = 1.0;
    D(i, i + 1) = -1.0;
  }
  const MatrixXd K = A.transpose() * (D * D.transpose()).fullPivLu().solve(D);
  const VectorXd e = VectorXd::Ones(n);

  const VectorXd theta = x.segment(0, n), td = x.segment(n + 2, n);
  const VectorXd sv = theta.array().sin(), cv = theta.array().cos();
  const MatrixXd S = sv.asDiagonal(), C = cv.asDiagonal();
  const VectorXd td2 = td.array().square();

  // Link CM velocities, and accelerations as affine functions of z = [θ̈; p̈x; p̈y].
  const VectorXd Xd = l * K.transpose() * S * td + e * x[2 * n + 2];
  const VectorXd Yd = -l * K.transpose() * C * td + e * x[2 * n + 3];
  MatrixXd Lx = MatrixXd::Zero(n, n + 2), Ly = MatrixXd::Zero(n, n + 2);
  Lx.leftCols(n) = l * K.transpose() * S;
  Lx.col(n) = e;
  Ly.leftCols(n) = -l * K.transpose() * C;
  Ly.col(n + 1) = e;
  const VectorXd bx = l * K.transpose() * C * td2, by = l * K.transpose() * S * td2;

  // Drag, eq. (6)-(8).
  const VectorXd dX = Xd.array() - vx, dY = Yd.array() - vy;
  const MatrixXd ct = P.ct * MatrixXd::Identity(n, n), cn = P.cn * MatrixXd::Identity(n, n);
  const VectorXd fd1x = -((ct * C * C + cn * S * S) * dX + (ct - cn) * S * C * dY);
  const VectorXd fd1y = -((ct - cn) * S * C * dX + (ct * S * S + cn * C * C) * dY);
  const VectorXd vrx = C * dX + S * dY, vry = -S * dX + C * dY;
  const VectorXd qx = vrx.array().sign() * vrx.array().square(), qy = vry.array().sign() * vry.array().square();
  const VectorXd fd2x = -(ct * C * qx - cn * S * qy);
  const VectorXd fd2y = -(ct * S * qx + cn * C * qy);
  const VectorXd fdx = fd1x + fd2x, fdy = fd1y + fd2y;

  // Added mass, eq. (5): f_A = −µn N (Ẍ, Ÿ) − (current term) θ̇.
  const MatrixXd Nxx = mu * S * S, Nxy = -mu * S * C, Nyy = mu * C * C;
  const VectorXd gax = -(-mu * S * C * vx - mu * S * S * vy) * td;
  const VectorXd gay = -(mu * C * C * vx + mu * S * C * vy) * td;

  // f = F z + g
  const MatrixXd Fx = -(Nxx * Lx + Nxy * Ly), Fy = -(Nxy * Lx + Nyy * Ly);
  const VectorXd gx = -(Nxx * bx + Nxy * by) + gax + fdx;
  const VectorXd gy = -(Nxy * bx + Nyy * by) + gay + fdy;

  MatrixXd M = MatrixXd::Zero(n + 2, n + 2);
  VectorXd r = VectorXd::Zero(n + 2);
  // Torque rows: (J + λ1) θ̈ + l S K (mẌ − f_x) − l C K (mŸ − f_y) = Dᵀu − λ2 θ̇ − λ3 |θ̇| θ̇
  M.topLeftCorner(n, n) = (J + P.lambda1) * MatrixXd::Identity(n, n);
  M.topRows(n) += l * S * K * (m * Lx - Fx) - l * C * K * (m * Ly - Fy);
  r.head(n) = D.transpose() * u - P.lambda2 * td - P.lambda3 * (td.array().abs() * td.array()).matrix() -
              (l * S * K * (m * bx - gx) - l * C * K * (m * by - gy));
  // Force rows: n m p̈ − eᵀ f = 0
  M.row(n) = -e.transpose() * Fx;
  M(n, n) += n * m;
  r[n] = e.dot(gx);
  M.row(n + 1) = -e.transpose() * Fy;
  M(n + 1, n + 1) += n * m;
  r[n + 1] = e.dot(gy);
  return M.fullPivLu().solve(r);
}

}  // namespace eelab
