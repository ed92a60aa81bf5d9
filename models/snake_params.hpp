#pragma once
// Physical and hydrodynamic parameters of the underwater snake robot.
// Defaults are the paper's (Kelasidi et al. 2015, sect. 5.1; model-notes §1).

#include <array>

namespace eelab {

struct SnakeParams {
  int links = 10;                               // n, 2..200
  double link_length_m = 0.28;                  // 2l
  double link_mass_kg = 0.6597;                 // m
  double ct = 0.2639;                           // tangential drag coefficient [N s/m and N s²/m²]
  double cn = 8.4;                              // normal drag coefficient
  double mu_n = 0.3958;                         // added mass of a link in its normal direction [kg]
  double lambda1 = 2.2988e-7;                   // added inertia of a link [kg m²]
  double lambda2 = 4.3103e-4;                   // linear fluid torque coefficient [N m s]
  double lambda3 = 2.2629e-5;                   // quadratic fluid torque coefficient [N m s²]
  std::array<double, 2> current_m_s{0.0, 0.0};  // ocean current (Vx, Vy), inertial frame

  double half_length() const { return 0.5 * link_length_m; }  // l
  double link_inertia() const {                               // J = m l² / 3
    return link_mass_kg * half_length() * half_length() / 3.0;
  }
  double total_mass() const { return links * link_mass_kg; }
};

}  // namespace eelab
