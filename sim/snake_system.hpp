#pragma once
// The snake robot driven by its gait through the joint PD controller (paper eq. 20),
//   u_i = φ̈*_i + kp (φ*_i − φ_i) + kd (φ̇*_i − φ̇_i),
// with the energy integrals of model-notes §1 as quadratures:
//   P = Σ u_i φ̇_i (eq. 24 integrand), kFluid = ∫ −(Σ f·v + Σ τ θ̇) dt (power to the fluid).
// The fluid power comes out of the accelerations (SnakeModel::accelerations_and_fluid_power), so a
// quadrature evaluation costs at most one accelerations call.
// The accelerations come from the closed form (SnakeModel) below SnakeArticulated::kFasterFromLinks
// links and from the O(n) articulated-body recursion (SnakeArticulated) from there on: the same
// equations, whichever is faster (docs/benchmarks.md, issue 14 goal 3).

#include <Eigen/Dense>

#include "models/gait.hpp"
#include "models/snake_articulated.hpp"
#include "models/snake_model.hpp"
#include "sim/robot_system.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

class SnakeSystem final : public RobotSystem {
 public:
  explicit SnakeSystem(const SnakeSpec& spec);

  const SnakeModel& model() const { return model_; }
  const Gait& gait() const { return gait_; }

  // Named views of a state x (the live frames use these, not offsets into x):
  // link centres X, Y [m] and link angles θ [rad], each of size n; joint angles φ [rad], size n − 1.
  void link_poses(const double* x, Eigen::VectorXd& X, Eigen::VectorXd& Y, Eigen::VectorXd& theta) const;
  Eigen::VectorXd joint_angles(const double* x) const;

  int state_size() const override { return model_.state_size(); }
  int quadrature_size() const override { return kBreakdown + model_.links() - 1; }
  bool rhs(double t, const double* x, double* xdot) override;
  bool quadrature_rhs(double t, const double* x, double* qdot) override;
  // x = [θ, p; θ̇, ṗ] and rhs copies the second half into the first (snake_system.cpp).
  int second_order_size() const override { return model_.links() + 2; }

  void initial_state(double* x) const override;
  double mass_kg() const override { return model_.params().total_mass(); }
  int breakdown_size() const override { return model_.links() - 1; }
  Eigen::Vector3d position(const double* x) const override;
  Eigen::Vector3d attitude(const double* x) const override;
  double speed(const double* x) const override;
  double forward_speed(const double* x) const override;
  double power(double t, const double* x) override;
  double cycle_period_s() const override { return gait_.period_s(); }
  EnergyAudit audit(const double* x0, const double* x1, const double* q1) override;
  void apply(double t, const InputEvent& event) override;

  // Joint torques u(t, x) (size n−1), written into the system's buffer.
  const Eigen::VectorXd& control(double t, const double* x);

  // Whether the accelerations come from SnakeArticulated (n ≥ kFasterFromLinks) or SnakeModel.
  bool uses_articulated() const { return use_articulated_; }

 private:
  SnakeModel model_;
  Gait gait_;
  double kp_, kd_;
  SnakeWorkspace ws_;
  SnakeArticulated articulated_;
  SnakeArticulatedWorkspace aws_;
  bool use_articulated_;
  // Accelerations for (x, u_) into acc and the fluid power, from whichever formulation is used.
  double accelerations_and_fluid_power(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> acc);
  Eigen::VectorXd phi_, phid_, u_, acc_, xcache_;
  // The gait reference φ*, φ̇*, φ̈* (columns 3k, 3k+1, 3k+2) at the last kRefTimes times asked
  // for: the Newton iterations and difference-quotient Jacobians of bdf and radau evaluate many
  // states at the same few times, and the reference costs one sincos a joint. Exact (the same
  // values); forgotten when the gait changes.
  static constexpr int kRefTimes = 4;
  Eigen::MatrixXd ref_;
  double ref_t_[kRefTimes];
  int ref_next_ = 0;
  void forget_references();
  // The accelerations' by-product, the fluid power, of the last (t, x) they were evaluated at
  // (by rhs or by quadrature_rhs): a quadrature at the same (t, x) reuses it (always with rk45;
  // CVODES evaluates the quadratures at the corrected state, which no rhs call has seen).
  double fluid_cache_ = 0.0;
  double tcache_ = -1.0;
  bool cache_valid_ = false;
};

}  // namespace eelab
