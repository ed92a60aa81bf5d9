#include "models/rov_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eelab {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

Matrix6d coriolis_matrix(const Matrix6d& M, const Vector6d& nu) {
  const Matrix6d Ms = 0.5 * (M + M.transpose());
  const Eigen::Vector3d n1 = nu.head<3>(), n2 = nu.tail<3>();
  const Eigen::Vector3d a = Ms.topLeftCorner<3, 3>() * n1 + Ms.topRightCorner<3, 3>() * n2;
  const Eigen::Vector3d b = Ms.bottomLeftCorner<3, 3>() * n1 + Ms.bottomRightCorner<3, 3>() * n2;
  Matrix6d C = Matrix6d::Zero();
  C.topRightCorner<3, 3>() = -skew(a);
  C.bottomLeftCorner<3, 3>() = -skew(a);
  C.bottomRightCorner<3, 3>() = -skew(b);
  return C;
}

Vector6d restoring_euler(double W, double B, double phi, double theta, const Eigen::Vector3d& rg,
                         const Eigen::Vector3d& rb) {
  const double sth = std::sin(theta), cth = std::cos(theta), sph = std::sin(phi), cph = std::cos(phi);
  const double xg = rg.x(), yg = rg.y(), zg = rg.z(), xb = rb.x(), yb = rb.y(), zb = rb.z();
  Vector6d g;
  g << (W - B) * sth, -(W - B) * cth * sph, -(W - B) * cth * cph,
      -(yg * W - yb * B) * cth * cph + (zg * W - zb * B) * cth * sph,
      (zg * W - zb * B) * sth + (xg * W - xb * B) * cth * cph, -(xg * W - xb * B) * cth * sph - (yg * W - yb * B) * sth;
  return g;
}

Eigen::Matrix3d rotation_zyx(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector4d quaternion_from_euler(double phi, double theta, double psi) {
  const double cr = std::cos(phi / 2), sr = std::sin(phi / 2), cp = std::cos(theta / 2), sp = std::sin(theta / 2),
               cy = std::cos(psi / 2), sy = std::sin(psi / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

Eigen::Vector3d euler_from_quaternion(const Eigen::Vector4d& qin) {
  const Eigen::Vector4d q = qin.normalized();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double phi = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double theta = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double psi = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return {phi, theta, psi};
}

Eigen::Matrix3d rotation_from_quaternion(const Eigen::Vector4d& qin) {
  const Eigen::Vector4d q = qin.normalized();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z), 1 - 2 * (x * x + z * z),
      2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

RovModel::RovModel(const RovParams& params) : params_(params) {
  M_sym_ = 0.5 * (params.M + params.M.transpose());
  M_ldlt_.compute(M_sym_);
  if (M_ldlt_.info() != Eigen::Success || !M_ldlt_.isPositive())
    throw std::invalid_argument("the ROV inertia matrix M must be symmetric positive definite");
  // Rigid-body part: [[m I, −m S(r_g)], [m S(r_g), I_r]] with I_r the rotational block of M.
  M_rb_.setZero();
  M_rb_.topLeftCorner<3, 3>() = params.mass_kg * Eigen::Matrix3d::Identity();
  M_rb_.topRightCorner<3, 3>() = -params.mass_kg * skew(params.rg_m);
  M_rb_.bottomLeftCorner<3, 3>() = params.mass_kg * skew(params.rg_m);
  M_rb_.bottomRightCorner<3, 3>() = M_sym_.bottomRightCorner<3, 3>();
  D_ = params.D;
}

Matrix6d RovModel::coriolis(const Vector6d& nu) const {
  return coriolis_matrix(params_.coriolis == CoriolisModel::full ? M_sym_ : M_rb_, nu);
}

Vector6d RovModel::restoring(const Eigen::Vector4d& q) const {
  const Eigen::Matrix3d R = rotation_from_quaternion(q);
  const Eigen::Vector3d fg = R.transpose() * Eigen::Vector3d(0, 0, params_.weight_n);
  const Eigen::Vector3d fb = -R.transpose() * Eigen::Vector3d(0, 0, params_.buoyancy_n);
  Vector6d g;
  g.head<3>() = -(fg + fb);
  g.tail<3>() = -(params_.rg_m.cross(fg) + params_.rb_m.cross(fb));
  return g;
}

void RovModel::derivative(const Eigen::Ref<const Vector13d>& x, const Vector6d& tau, Eigen::Ref<Vector13d> xdot) const {
  const Eigen::Vector4d q = x.segment<4>(3);
  const Vector6d nu = x.segment<6>(7);
  const Eigen::Matrix3d R = rotation_from_quaternion(q);
  xdot.head<3>() = R * nu.head<3>();
  const double p = nu[3], qq = nu[4], r = nu[5];
  // q̇ = ½ q ⊗ [0, ω]
  xdot[3] = 0.5 * (-q[1] * p - q[2] * qq - q[3] * r);
  xdot[4] = 0.5 * (q[0] * p + q[2] * r - q[3] * qq);
  xdot[5] = 0.5 * (q[0] * qq - q[1] * r + q[3] * p);
  xdot[6] = 0.5 * (q[0] * r + q[1] * qq - q[2] * p);
  const Vector6d force = tau - coriolis(nu) * nu - D_ * nu - restoring(q);
  xdot.segment<6>(7) = M_ldlt_.solve(force);
}

double RovModel::kinetic_energy(const Vector6d& nu) const { return 0.5 * nu.dot(M_sym_ * nu); }

double RovModel::kinetic_energy_rigid(const Vector6d& nu) const { return 0.5 * nu.dot(M_rb_ * nu); }

double RovModel::potential_energy(const Eigen::Ref<const Vector13d>& x) const {
  const Eigen::Matrix3d R = rotation_from_quaternion(x.segment<4>(3));
  const double zg = x[2] + (R * params_.rg_m)[2], zb = x[2] + (R * params_.rb_m)[2];
  // Referred to z = 0, level attitude, as documented in the header (the plain −W z_g + B z_b is
  // −W r_g,z + B r_b,z ≈ 6.8 kJ there). Only differences of U are used, so results do not change.
  return -params_.weight_n * (zg - params_.rg_m.z()) + params_.buoyancy_n * (zb - params_.rb_m.z());
}

Vector13d RovModel::state_from_pose(const Vector6d& eta, const Vector6d& nu) {
  Vector13d x;
  x.head<3>() = eta.head<3>();
  x.segment<4>(3) = quaternion_from_euler(eta[3], eta[4], eta[5]);
  x.segment<6>(7) = nu;
  return x;
}

Vector6d RovModel::pose(const Eigen::Ref<const Vector13d>& x) {
  Vector6d eta;
  eta.head<3>() = x.head<3>();
  eta.tail<3>() = euler_from_quaternion(x.segment<4>(3));
  return eta;
}

}  // namespace eelab
