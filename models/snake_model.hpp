#pragma once
// Planar n-link underwater snake robot in closed form (Kelasidi et al. 2014/2015, eq. 10-17;
// model-notes §1).
//
//   state x = [θ (n); p (2); θ̇ (n); ṗ (2)] ∈ R^{2n+4}, input u ∈ R^{n−1} (joint torques, N m)
//   M_θ θ̈ + W_θ θ̇² + V_θ θ̇ + Λ₃|θ̇|θ̇ + K_Dx f_Dx + K_Dy f_Dy = Dᵀu        (eq. 12)
//   p̈ = −M_p [...] [lKᵀ(C_θθ̇² + S_θθ̈); lKᵀ(S_θθ̇² − C_θθ̈)] − M_p [...] V^a θ̇ + M_p eᵀ f_D  (eq. 10)
//
// Link n is the head, link 1 the tail; joint angles φ = Dθ (φ_i = θ_i − θ_{i+1}).
// Forces in N, torques in N m, power in W (positive when the actuators do work on the body).
// The model is a const object; every per-run buffer lives in SnakeWorkspace, so that the
// evaluation allocates nothing once the workspace exists.
//
// How the closed form is evaluated (same equations, O(n²) instead of O(n³) apart from the
// factorisation of M_θ; docs/benchmarks.md):
//  - K·, Kᵀ· and V· = K(Kᵀ·) are never dense products. From K = Aᵀ(DDᵀ)⁻¹D: D Kᵀ = A and
//    eᵀKᵀ = 0, so y = Kᵀv is the mean-free prefix sum y_{i+1} = y_i − (v_i + v_{i+1}), and K w is
//    its transpose (a suffix sum of the mean-free w, then Aᵀ): O(n) each.
//  - K S²Kᵀ and K SC Kᵀ in one O(n²) sweep of that recurrence over whole rows (K C²Kᵀ = V − K S²Kᵀ
//    since V = KKᵀ); K₁Kᵀ and K₂Kᵀ are never formed: only their products with C_θθ̇², S_θθ̇² are
//    needed (O(n) compositions of the above and the rank-one terms of K₁, K₂).
//  - M_θ is symmetric positive definite: only its lower triangle is formed, and it is factorised
//    by Cholesky (hand-written up to kSmallCholesky links, Eigen's blocked LLT above).
//  - sin θ_i and cos θ_i in one loop (one sincos per link).
//  - accelerations_and_fluid_power() also returns fluid_power() of the same state, from the link
//    velocities, drag and link accelerations the accelerations already computed.

#include <Eigen/Dense>

#include "models/snake_params.hpp"

namespace eelab {

struct SnakeWorkspace {
  explicit SnakeWorkspace(int links);
  // per-link arrays
  Eigen::ArrayXd s, c, s2, c2, sc, td, td2, xd, yd, fdx, fdy, t1, t2, t3, w, a1e, a2e, kr1, kr2, kr3, kr4, g1, g2, rhs,
      tdd, ax, ay, v1, v2, mean_s, mean_c, suf_s, suf_c, b_s, b_c;
  // n×n: K S² Kᵀ, K SC Kᵀ, M_θ (lower triangle; overwritten by its Cholesky factor)
  Eigen::MatrixXd pss, psc, mtheta;
  Eigen::LLT<Eigen::MatrixXd> llt;  // links > SnakeModel::kSmallCholesky
};

class SnakeModel {
 public:
  // Up to this many links M_θ is factorised by the hand-written Cholesky, above by Eigen::LLT
  // (blocked; faster for large n).
  static constexpr int kSmallCholesky = 32;

  explicit SnakeModel(const SnakeParams& params);

  const SnakeParams& params() const { return params_; }
  int links() const { return n_; }
  int state_size() const { return state_size_of(n_); }
  static constexpr int state_size_of(int links) { return 2 * links + 4; }  // [θ (n); p (2); θ̇; ṗ]

  // Accelerations [θ̈ (n); p̈ (2)] for the state x and joint torques u (closed form).
  void accelerations(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                     SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc) const;

  // The same accelerations, and returns fluid_power(x, acc) as a by-product (one O(n) loop more).
  double accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u, SnakeWorkspace& ws,
                                       Eigen::Ref<Eigen::VectorXd> acc) const;

  // ẋ = [θ̇; ṗ; θ̈; p̈].
  void derivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> xdot) const;

  // Power the body delivers to the fluid, −Σ(f·v) − Σ τ θ̇ [W] (≥ 0 for pure drag), for the state x
  // with accelerations acc. f = added mass + drag forces on the link CMs, τ the fluid torques.
  double fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& acc,
                     SnakeWorkspace& ws) const;

  // Rigid-body kinetic energy ½ m Σ|v_i|² + ½ J Σ θ̇² [J].
  double kinetic_energy_rigid(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const;
  // Kinetic energy of the added fluid mass and inertia, ½ µn Σ (n̂_i·v_i)² + ½ λ1 Σ θ̇² [J].
  double kinetic_energy_added(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const;

  // Link CM positions X, Y (size n) and velocities Ẋ, Ẏ.
  void link_positions(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> X,
                      Eigen::Ref<Eigen::VectorXd> Y) const;
  void link_velocities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> Xd,
                       Eigen::Ref<Eigen::VectorXd> Yd) const;

  // Joint angles φ = Dθ and rates φ̇ = Dθ̇ (size n−1).
  void joints(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> phi,
              Eigen::Ref<Eigen::VectorXd> phi_dot) const;

  // Heading θ̄ = eᵀθ/n and forward velocity v̄_t = ṗx cos θ̄ + ṗy sin θ̄.
  double heading(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  double forward_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // A state with joint angles φ, rates φ̇, heading θ̄ and heading rate, CM p and ṗ:
  // θ from [D; eᵀ/n] θ = [φ; θ̄].
  Eigen::VectorXd state_from_joints(const Eigen::VectorXd& phi, const Eigen::VectorXd& phi_dot, double heading,
                                    double heading_rate, const Eigen::Vector2d& p, const Eigen::Vector2d& p_dot) const;

  // The paper's matrices (dense; the evaluation above uses the O(n) operators instead, except
  // V in M_θ and K's columns in the K S²Kᵀ sweep).
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& D() const { return D_; }
  const Eigen::MatrixXd& K() const { return K_; }
  const Eigen::MatrixXd& V() const { return V_; }

 private:
  double accelerations_impl(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                            SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc, bool with_fluid_power) const;
  // sin, cos of θ and θ̇ into ws.s, ws.c, ws.td; link CM velocities into ws.xd, ws.yd.
  void kinematics(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeWorkspace& ws) const;
  void drag(SnakeWorkspace& ws) const;  // fills fdx, fdy from xd, yd, s, c
  // −(fluid forces · link velocities + fluid torques · θ̇) from ws (s, c, td, tdd, xd, yd, fdx, fdy
  // and the link accelerations − p̈ in ax, ay) and p̈ = (pddx, pddy).
  double fluid_power_of(const SnakeWorkspace& ws, double pddx, double pddy) const;
  void products(SnakeWorkspace& ws) const;    // ws.pss = K S² Kᵀ, ws.psc = K SC Kᵀ
  void solve_mass(SnakeWorkspace& ws) const;  // ws.tdd = M_θ⁻¹ ws.rhs (lower triangle of ws.mtheta)

  SnakeParams params_;
  int n_;
  double l_, m_, J_;
  Eigen::MatrixXd A_, D_, K_, V_;
  Eigen::PartialPivLU<Eigen::MatrixXd> joint_map_;  // LU of [D; eᵀ/n]
};

// y = Kᵀ v and y = K w in O(n) (K = Aᵀ(DDᵀ)⁻¹D of n links; v, w, y of size n, y distinct from the
// input). Exposed for the tests (against the dense K).
void snake_apply_Kt(int n, const double* v, double* y);
void snake_apply_K(int n, const double* w, double* y);

// In-place Cholesky of the lower triangle of the column-major n×n SPD matrix L (the strict upper
// triangle is not read; on return the lower triangle holds the factor with its diagonal inverted)
// and the solution x of L Lᵀ x = b (x may alias b). Returns false if the matrix is not positive
// definite. The factorisation SnakeModel uses up to kSmallCholesky links; exposed for the tests.
bool snake_cholesky_solve(int n, double* L, const double* b, double* x);

}  // namespace eelab
