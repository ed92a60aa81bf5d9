#pragma once
// Parameters of the 6-DOF ROV (Fossen 2011; the paper's sect. 5.2; model-notes §2).
// Body frame: x forward, y starboard, z down; NED inertial frame.

#include <Eigen/Dense>

namespace eelab {

enum class CoriolisModel { full, rigid_body };

struct RovParams {
  double mass_kg = 3184.0;
  double gravity_m_s2 = 9.81;
  double weight_n = 3184.0 * 9.81;                      // W
  double buoyancy_n = 3184.0 * 9.81;                    // B (neutrally buoyant)
  Eigen::Vector3d rg_m{-0.00234, 0.00301, -0.02119};    // centre of gravity, body frame
  Eigen::Vector3d rb_m{0.12, 0.0, 0.197};               // centre of buoyancy, body frame
  Eigen::Matrix<double, 6, 6> M = paper_mass_matrix();  // system inertia incl. added mass
  Eigen::Matrix<double, 6, 6> D = paper_damping();      // linear damping
  CoriolisModel coriolis = CoriolisModel::full;

  // The matrix printed in sect. 5.2: [[1.1 m I3, −m S(r_g)], [m S(r_g), I_r]] (rounded as printed).
  static Eigen::Matrix<double, 6, 6> paper_mass_matrix() {
    Eigen::Matrix<double, 6, 6> M;
    M << 3502.4, 0, 0, 0, -67.5, -9.6, 0, 3502.4, 0, 67.5, 0, -7.5, 0, 0, 3502.4, 9.6, 7.5, 0, 0, 67.5, 9.6, 1964.2, 0,
        -120, -67.5, 0, 7.5, 0, 3209.2, 7, -9.6, -7.5, 0, -120, 7, 3031.2;
    return M;
  }
  static Eigen::Matrix<double, 6, 6> paper_damping() {
    Eigen::Matrix<double, 6, 1> d;
    d << 1321, 2525, 2525, 192, 192, 192;
    return d.asDiagonal();
  }
};

}  // namespace eelab
