#pragma once
// Joint reference generator of the general sinusoidal gait (paper eq. 19):
//   φ*_i(t) = α g(i,n) sin(ω t + (i−1) δ) + γ ,  i = 1..n−1
// with g(i,n) = 1 (lateral undulation), g(i,n) = (n−i)/(n+1) (eel-like) or a
// user profile. Angles in rad, ω in rad/s. Joint i = 1 is next to the tail (link 1).

#include <Eigen/Dense>
#include <vector>

namespace eelab {

enum class GaitPattern { lateral, eel, custom };

struct GaitParams {
  GaitPattern pattern = GaitPattern::lateral;
  double alpha_rad = 0.5235987755982988;    // 30°
  double omega_rad_s = 2.0943951023931953;  // 120°/s
  double delta_rad = 0.6981317007977318;    // 40°
  double gamma_rad = 0.0;
  std::vector<double> profile;  // g(i,n) for pattern == custom, size n−1
};

// Amplitude scale g(i,n) of every joint, i = 1..n−1 (index i−1).
Eigen::VectorXd gait_profile(const GaitParams& gait, int links);

// φ*, φ̇*, φ̈* at time t; the outputs must be sized n−1 (no allocation).
//
// change(t_c, new, T) switches to new parameters from t_c, blended over T seconds with the
// quintic s(u) = 10u³ − 15u⁴ + 6u⁵ (u = (t − t_c)/T), so φ*, φ̇* and φ̈* stay continuous:
//   A_i(t) = A_i⁰ + s (A_i¹ − A_i⁰)   (A_i = α g(i,n)),   δ(t), γ(t) likewise,
//   ω(t) = ω⁰ + s (ω¹ − ω⁰),  Θ(t) = Θ(t_c) + ∫ ω dt   (the phase never jumps),
//   φ*_i = A_i sin(Θ + (i−1) δ) + γ, differentiated exactly (product and chain rules).
// Without a change, Θ = ω t and this is eq. (19). Valid for t ≥ the last change time.
class Gait {
 public:
  Gait(const GaitParams& params, int links);
  void reference(double t, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> phi_dot,
                 Eigen::Ref<Eigen::VectorXd> phi_ddot) const;
  void change(double t_change, const GaitParams& params, double blend_s);
  const GaitParams& params() const { return params_; }  // the target parameters
  double period_s() const;                              // 2π/ω of the target parameters
  int joints() const { return static_cast<int>(amplitude_.size()); }

 private:
  GaitParams params_, from_;
  int links_;
  Eigen::VectorXd amplitude_, amplitude_from_;    // α g(i,n), target and before the change
  double t0_ = 0.0, blend_ = 0.0, theta0_ = 0.0;  // change time, blend duration, Θ(t0)
};

}  // namespace eelab
