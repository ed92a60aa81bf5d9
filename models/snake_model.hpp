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

#include <Eigen/Dense>

#include "models/snake_params.hpp"

namespace eelab {

struct SnakeWorkspace {
  explicit SnakeWorkspace(int links);
  // per-link vectors
  Eigen::VectorXd s, c, s2, c2, sc, td, td2, tdabs, xd, yd, vrx, vry, fdx, fdy, tmp1, tmp2, tmp3,
      a1e, a2e, r1, r2, r3, r4, kr1, kr2, kr3, kr4, rhs, tdd, ax, ay;
  // n×n matrices
  Eigen::MatrixXd ktmp, pss, psc, k1kt, k2kt, mtheta;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

class SnakeModel {
 public:
  explicit SnakeModel(const SnakeParams& params);

  const SnakeParams& params() const { return params_; }
  int links() const { return n_; }
  int state_size() const { return 2 * n_ + 4; }

  // Accelerations [θ̈ (n); p̈ (2)] for the state x and joint torques u (closed form).
  void accelerations(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                     SnakeWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc) const;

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

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& D() const { return D_; }
  const Eigen::MatrixXd& K() const { return K_; }
  const Eigen::MatrixXd& V() const { return V_; }

 private:
  void drag(SnakeWorkspace& ws) const;  // fills vrx, vry, fdx, fdy from xd, yd, s, c

  SnakeParams params_;
  int n_;
  double l_, m_, J_;
  Eigen::MatrixXd A_, D_, K_, Kt_, V_, Dt_;
  Eigen::PartialPivLU<Eigen::MatrixXd> joint_map_;  // LU of [D; eᵀ/n]
};

}  // namespace eelab
