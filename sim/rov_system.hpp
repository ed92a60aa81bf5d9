#pragma once
// The ROV under constant body-frame thrust τ, with the energy integrals of model-notes §2:
//   P = τ·ν (eq. 26 integrand), kFluid = ∫ νᵀDν dt (energy dissipated by linear damping).

#include "models/rov_model.hpp"
#include "sim/robot_system.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

class RovSystem final : public RobotSystem {
 public:
  explicit RovSystem(const RovSpec& spec);

  const RovModel& model() const { return model_; }
  void set_thrust(const Vector6d& tau) { tau_ = tau; }
  // Named view of a state x: the body-frame velocity ν = [u v w (m/s), p q r (rad/s)].
  static Vector6d velocity(const double* x) { return Eigen::Map<const Vector6d>(x + kVelocityOffset); }

  int state_size() const override { return RovModel::kStateSize; }
  int quadrature_size() const override { return kBreakdown + 6; }
  bool rhs(double t, const double* x, double* xdot) override;
  bool quadrature_rhs(double t, const double* x, double* qdot) override;

  void initial_state(double* x) const override;
  double mass_kg() const override { return model_.params().mass_kg; }
  int breakdown_size() const override { return 6; }
  Eigen::Vector3d position(const double* x) const override;
  Eigen::Vector3d attitude(const double* x) const override;
  double speed(const double* x) const override;
  double forward_speed(const double* x) const override { return x[7]; }
  double power(double t, const double* x) override;
  EnergyAudit audit(const double* x0, const double* x1, const double* q1) override;
  void apply(double, const InputEvent& event) override {
    if (event.tau) tau_ = *event.tau;
  }

 private:
  static constexpr int kVelocityOffset = 7;  // x = [η₁ (3), quaternion (4), ν (6)]
  RovModel model_;
  Vector6d tau_;
  Vector13d x0_;
};

}  // namespace eelab
