#pragma once
// The snake robot's dynamics in O(n): an articulated-body recursion (Featherstone's ABA,
// "Rigid Body Dynamics Algorithms", 2008, ch. 7, in planar classical-acceleration form) for the
// chain of n links, as a third formulation beside the closed form (SnakeModel, O(n²)) and the
// Newton-Euler assembly (newton_euler_accelerations, O(n³)). Same equations (model-notes §1),
// same state, inputs and outputs as SnakeModel::accelerations.
//
// Links 0..n−1 (the paper's 1..n: 0 the tail, n−1 the head); joint k joins links k and k+1 at the point
//   P_k = c_k + l t̂_k = c_{k+1} − l t̂_{k+1},   t̂ = (cos θ, sin θ), n̂ = (−sin θ, cos θ),
// c_k the link CM. Every spatial quantity of link k is a 3-vector at its CM in inertial axes:
// motion (θ̈ [rad/s²], a_x, a_y [m/s²]: the classical CM acceleration), force (moment about the CM
// [N m], f_x, f_y [N]).
//
//   link inertia    I_k = diag(J + λ1, m 1 + µn n̂_k n̂_kᵀ)            [kg m², kg]
//     (the added mass µn acts on the normal CM acceleration, f_A = −µn n̂ n̂ᵀ a, and the added
//      inertia λ1 on θ̈: both are part of the link's anisotropic spatial inertia). At the CM it
//      has no velocity-product term: in the plane ω × Iω = 0, and f_A acts on the inertial a.
//   external force  f^e_k = (−λ2 θ̇ − λ3|θ̇|θ̇,  f_D − µn n̂ (t̂·V_c) θ̇)          [N m, N]
//     the fluid torques without λ1, drag f_D (eq. 6-8) and the current term of the added-mass
//     force (eq. 5), V_c the current: all velocity-dependent, so known before the recursion.
//   joint k         a_{k+1} = X_k a_k + s_{k+1} q̈_k + b_{k+1},  q̈_k = θ̈_{k+1} − θ̈_k
//     X_k: motion shift from c_k to c_{k+1}, r = l(t̂_k + t̂_{k+1}): (θ̈, a + θ̈ ρ_k), ρ_k = ẑ × r;
//     X_kᵀ shifts a force from c_{k+1} to c_k: (moment + r × f, f)
//     s_{k+1} = (1, l n̂_{k+1})   (rotation about P_k seen at c_{k+1})
//     b_{k+1} = (0, −l θ̇_k² t̂_k − l θ̇_{k+1}² t̂_{k+1})   (centripetal terms)
//     joint force: the moment about P_k of what link k exerts on link k+1 is the actuator's −u_k
//     (link k gets +u_k: Dᵀu).
//
// Backward pass (head to tail): I^A_{n−1} = I_{n−1}, p^A_{n−1} = −f^e_{n−1}; for j = k+1:
//   U = I^A_j s_j, d = s_jᵀ U, I^a = I^A_j − U Uᵀ/d, p^a = p^A_j + I^a b_j + U (−u_k − s_jᵀ p^A_j)/d,
//   I^A_k = I_k + X_kᵀ I^a X_k,  p^A_k = −f^e_k + X_kᵀ p^a.
// The tail is the floating base (no parent): a_0 = −(I^A_0)⁻¹ p^A_0.
// Forward pass (tail to head): a' = X_k a_k + b_j, q̈_k = (−u_k − s_jᵀ p^A_j − Uᵀ a')/d,
//   a_j = a' + s_j q̈_k.   Then θ̈_k = a_k[0] and p̈ = (1/n) Σ_k (a_k[1], a_k[2]) (equal link masses).
// Every I^A is symmetric positive definite (an articulated-body inertia), so d > 0 and the 3×3
// solve at the base is well conditioned; cost ≈ 170 flops and one sincos per link.
//
// The model is a const object; the per-run buffers live in SnakeArticulatedWorkspace, and the
// evaluation allocates nothing once the workspace exists.

#include <vector>

#include <Eigen/Dense>

#include "models/snake_params.hpp"

namespace eelab {

struct SnakeArticulatedWorkspace {
  explicit SnakeArticulatedWorkspace(int links);
  // One record per link (struct of scalars, so the recursion stays in cache: 200 links ≈ 40 kB).
  struct Link {
    double s, c, td;           // sin θ, cos θ, θ̇
    double vx, vy;             // CM velocity [m/s]
    double fdx, fdy;           // drag [N]
    double ia[6];              // articulated inertia (00, 01, 02, 11, 12, 22), (θ, x, y) order
    double pa[3];              // articulated bias force
    double u[3], d_inv, qbar;  // U = I^A s, 1/d, −u_k − sᵀ p^A (joint into this link)
    double rx, ry, bx, by;     // ρ and the centripetal b of the joint into this link
    double acc[3];             // (θ̈, a_x, a_y)
  };
  std::vector<Link> links;
};

class SnakeArticulated {
 public:
  // From this many links on the recursion is faster than the closed form, and SnakeSystem uses
  // it. Measured (docs/benchmarks.md, "Issue 14 goal 3"): faster at every n from 2 to 200
  // (2.2-2.5× up to n = 12, 33× at n = 200), so from the smallest snake on.
  static constexpr int kFasterFromLinks = 2;

  explicit SnakeArticulated(const SnakeParams& params);

  const SnakeParams& params() const { return params_; }
  int links() const { return n_; }

  // Accelerations [θ̈ (n); p̈ (2)] for the state x = [θ; p; θ̇; ṗ] and joint torques u (size n−1).
  void accelerations(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                     SnakeArticulatedWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc) const;

  // The same, and returns the power the body delivers to the fluid, −Σ f·v − Σ τ θ̇ [W]
  // (as SnakeModel::fluid_power: f = added mass + drag on the link CMs, τ the fluid torques).
  double accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u, SnakeArticulatedWorkspace& ws,
                                       Eigen::Ref<Eigen::VectorXd> acc) const;

 private:
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  SnakeArticulatedWorkspace& ws, Eigen::Ref<Eigen::VectorXd> acc, bool with_fluid_power) const;
  void velocities_and_drag(const Eigen::Ref<const Eigen::VectorXd>& x, SnakeArticulatedWorkspace& ws) const;

  SnakeParams params_;
  int n_;
  double l_, m_, rot_inertia_;  // l, m, J + λ1
};

}  // namespace eelab
