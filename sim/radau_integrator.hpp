#pragma once
// Radau IIA of order 5 (three-stage collocation at the right Radau points), for stiff problems:
// one-step, L-stable, stiffly accurate; the method of Hairer & Wanner, "Solving Ordinary
// Differential Equations II", §IV.8 (their RADAU5), written here on Eigen.
//
//   stages   Y_i = y_n + Z_i,  Z = h (A ⊗ I) F(Z),  F_i = f(t_n + c_i h, y_n + Z_i),  y_{n+1} = Y_3
//   Newton   simplified, with one Jacobian J; A⁻¹ = T Λ T⁻¹ (one real eigenvalue γ, one complex
//            pair α ± iβ) splits the 3n×3n system into one real n×n matrix γ/h − J and one
//            complex n×n matrix (α − iβ)/h − J, each LU-factorised once per (J, h)
//            (sim/shifted_lu.hpp: m×m with a second-order structure)
//   error    the embedded order-3 formula with b̂₀ = 1/γ, filtered by (γ/h − J)⁻¹ (stiff
//            components are not overestimated); the step size follows err^(−1/4) with
//            Gustafsson's predictive controller, by a factor within [0.2, 10] a step and none
//            above 1 right after a rejection; a step ending within 1e-4 h of t_stop is
//            stretched to it (RADAU5's rules)
//   dense    the collocation polynomial through y_n and the three stages (cubic in s = (t − t_n)/h)
//   quadratures  integrated by the same collocation rule from the converged stages, outside the
//            Newton system; their error (the order-5 rule against the embedded order-3 one,
//            unfiltered: the quadratures are not stiff, and their coupling ∂g/∂x is left out) is
//            part of the error test.
// The Jacobian is a forward difference quotient, recomputed only when the Newton iteration
// converges slowly or fails; the LU factors are reused while h stays within [1, 1.2] of its value.
// Nothing is allocated after construction.

#include <Eigen/Dense>

#include "sim/integrator.hpp"

namespace eelab {

std::unique_ptr<Integrator> make_radau_integrator(OdeSystem& system, const SolverSettings& settings);

// The method's constants, derived at first use from its collocation conditions (not typed in);
// exposed so the tests can check them against the published values.
struct RadauTableau {
  Eigen::Vector3d c;   // nodes (4 − √6)/10, (4 + √6)/10, 1
  Eigen::Matrix3d A;   // a_ij with Σ_j a_ij c_j^(k−1) = c_i^k / k, k = 1..3
  Eigen::Vector3d b;   // last row of A (stiffly accurate)
  Eigen::Matrix3d T;   // columns: real eigenvector, real and imaginary part of a complex one, of A⁻¹
  Eigen::Matrix3d TI;  // T⁻¹
  double gamma = 0.0;  // real eigenvalue of A⁻¹
  double alpha = 0.0;  // complex pair α ± iβ of A⁻¹ (β > 0); T⁻¹A⁻¹T = [γ 0 0; 0 α β; 0 −β α]
  double beta = 0.0;
  Eigen::Vector3d bhat;  // the embedded order-3 weights at c, with b̂₀ = 1/γ at the step's start
  Eigen::Vector3d E;     // error = (γ/h − J)⁻¹ (f(t_n, y_n) + Σ E_i Z_i / h)
  Eigen::Matrix3d P;     // dense output: y(t_n + s h) = y_n + Σ_k (Σ_i P_ki Z_i) s^(k+1), k = 0..2
};
const RadauTableau& radau_tableau();

}  // namespace eelab
