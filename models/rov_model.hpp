#pragma once
// 6-DOF ROV in Fossen's vector form (Fossen 2011; model-notes §2):
//
//   M ν̇ + C(ν) ν + D ν + g(η) = τ ,     η̇ = J(η) ν
//
// η = [x y z φ θ ψ] (NED position, zyx Euler angles), ν = [u v w p q r] (body velocities).
// Internally the attitude is a unit quaternion q = [q0 q1 q2 q3] (Hamilton, body→NED), so the
// kinematics stay regular through θ = ±90°:  ṗ = R(q) ν₁ ,  q̇ = ½ q ⊗ [0; ν₂].
//   state x = [p_ned (3); q (4); ν (6)] ∈ R^13
// C(ν): Fossen's m2c of the symmetrised M (or of the rigid-body part only).
// g(η): weight W at r_g and buoyancy B at r_b, expressed in the body frame.
// Power delivered by the thrusters P = τ·ν [W]; mechanical energy ½νᵀMν + U(η) [J] with
// U = −W z_g + B z_b + const (NED z of the two centres; U = 0 at z = 0, level attitude), so
// d/dt(½νᵀMν + U) = τ·ν − νᵀDν.

#include <Eigen/Dense>

#include "models/rov_params.hpp"

namespace eelab {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector13d = Eigen::Matrix<double, 13, 1>;

Eigen::Matrix3d skew(const Eigen::Vector3d& a);  // S(a) b = a × b
// Fossen's m2c: Coriolis-centripetal matrix of a 6×6 inertia matrix (symmetrised first).
Matrix6d coriolis_matrix(const Matrix6d& M, const Vector6d& nu);
// Fossen's gvect in Euler angles, for reference and tests.
Vector6d restoring_euler(double W, double B, double phi, double theta, const Eigen::Vector3d& rg,
                         const Eigen::Vector3d& rb);
// Rotation body→NED of zyx Euler angles, and quaternion conversions.
Eigen::Matrix3d rotation_zyx(double phi, double theta, double psi);
Eigen::Vector4d quaternion_from_euler(double phi, double theta, double psi);
Eigen::Vector3d euler_from_quaternion(const Eigen::Vector4d& q);
Eigen::Matrix3d rotation_from_quaternion(const Eigen::Vector4d& q);  // q is normalised inside

class RovModel {
 public:
  static constexpr int kStateSize = 13;
  explicit RovModel(const RovParams& params);

  const RovParams& params() const { return params_; }

  void derivative(const Eigen::Ref<const Vector13d>& x, const Vector6d& tau, Eigen::Ref<Vector13d> xdot) const;

  // Body-frame restoring force vector g for attitude quaternion q.
  Vector6d restoring(const Eigen::Vector4d& q) const;
  Matrix6d coriolis(const Vector6d& nu) const;
  // ½ νᵀ M ν [J] and the potential U(η) [J] (zero at z = 0, level attitude).
  double kinetic_energy(const Vector6d& nu) const;
  double kinetic_energy_rigid(const Vector6d& nu) const;  // ½ νᵀ M_RB ν, the rigid-body part
  double potential_energy(const Eigen::Ref<const Vector13d>& x) const;

  // State from η = [x y z φ θ ψ] (angles in rad) and ν.
  static Vector13d state_from_pose(const Vector6d& eta, const Vector6d& nu);
  static Vector6d pose(const Eigen::Ref<const Vector13d>& x);  // η with Euler angles in rad

 private:
  RovParams params_;
  Matrix6d M_sym_, M_rb_, D_;
  Eigen::LDLT<Matrix6d> M_ldlt_;
};

}  // namespace eelab
