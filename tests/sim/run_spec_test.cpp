// Tests of sim/run_spec and sim/run_result: unit conversions of the user-facing values (degrees)
// to the model's SI values, the defaults of the paper's set-ups, and the names used in results.

#include <gtest/gtest.h>

#include <numbers>

#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"
#include "tests/support/test_numbers.hpp"

namespace eelab {
namespace {

using test::kDeg;

TEST(RunSpec, GaitSpecConvertsDegreesToRadians) {
  // α, δ, γ in degrees and ω in degrees per second (model-notes §1) → radians and rad/s; pattern
  // and profile copied. Tolerance: one rounding (1e-15 relative).
  GaitSpec g;
  g.pattern = GaitPattern::custom;
  g.alpha_deg = 40;
  g.omega_deg_s = 90;
  g.delta_deg = 50;
  g.gamma_deg = -3;
  g.profile = {0.1, 0.2};
  const GaitParams p = g.to_params();
  EXPECT_EQ(p.pattern, GaitPattern::custom);
  EXPECT_NEAR(p.alpha_rad, 40 * kDeg, 1e-15);
  EXPECT_NEAR(p.omega_rad_s, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(p.delta_rad, 50 * kDeg, 1e-15);
  EXPECT_NEAR(p.gamma_rad, -3 * kDeg, 1e-16);
  EXPECT_EQ(p.profile, g.profile);
}

TEST(RunSpec, DefaultsAreThePapersSetUps) {
  // Snake: gait α = 30°, ω = 120°/s, δ = 40°, γ = 0, lateral; kp = 200, kd = 5; stop at 4 m
  // (model-notes §1). The GaitSpec defaults equal the GaitParams defaults. ROV: τ = [2000, 0…],
  // ν(0) = [0, 0, −2, 0, 0, 0], η(0) = 0 (model-notes §2).
  const RunSpec r;
  EXPECT_EQ(r.snake.gait.pattern, GaitPattern::lateral);
  EXPECT_EQ(r.snake.gait.alpha_deg, 30.0);
  EXPECT_EQ(r.snake.gait.omega_deg_s, 120.0);
  EXPECT_EQ(r.snake.gait.delta_deg, 40.0);
  EXPECT_EQ(r.snake.gait.gamma_deg, 0.0);
  EXPECT_EQ(r.snake.kp, 200.0);
  EXPECT_EQ(r.snake.kd, 5.0);
  EXPECT_EQ(r.stop.distance_m, 4.0);
  EXPECT_EQ(r.stop.metric, DistanceMetric::euclidean);
  const GaitParams from_spec = r.snake.gait.to_params(), defaults;
  EXPECT_NEAR(from_spec.alpha_rad, defaults.alpha_rad, 1e-15);
  EXPECT_NEAR(from_spec.omega_rad_s, defaults.omega_rad_s, 1e-15);
  EXPECT_NEAR(from_spec.delta_rad, defaults.delta_rad, 1e-15);
  EXPECT_EQ(r.rov.tau, (Vector6d() << 2000, 0, 0, 0, 0, 0).finished());
  EXPECT_EQ(r.rov.initial_velocity, (Vector6d() << 0, 0, -2, 0, 0, 0).finished());
  EXPECT_EQ(r.rov.initial_pose, Vector6d::Zero());
  // paper parameters (sect. 5.1): 2l = 0.28 m, m = 0.6597 kg
  EXPECT_EQ(r.snake.params.link_length_m, 0.28);
  EXPECT_EQ(r.snake.params.link_mass_kg, 0.6597);
}

TEST(RunSpec, RovPoseAndVelocityConvertOnlyTheAngularParts) {
  // η = [m m m deg deg deg] and ν = [m/s ×3, deg/s ×3]: positions and linear velocities unchanged.
  RovSpec s;
  s.initial_pose << 1, 2, 3, 90, -45, 180;
  s.initial_velocity << 0.5, -0.5, 2, 30, 60, -90;
  const Vector6d eta = s.pose_si(), nu = s.velocity_si();
  EXPECT_EQ(eta.head<3>(), Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(eta[3], std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(eta[4], -std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(eta[5], std::numbers::pi, 1e-15);
  EXPECT_EQ(nu.head<3>(), Eigen::Vector3d(0.5, -0.5, 2));
  EXPECT_NEAR(nu[3], std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR(nu[5], -std::numbers::pi / 2, 1e-15);
}

TEST(RunSpec, Names) {
  EXPECT_STREQ(to_string(RobotKind::snake), "snake");
  EXPECT_STREQ(to_string(RobotKind::rov), "rov");
  EXPECT_STREQ(to_string(DistanceMetric::euclidean), "euclidean");
  EXPECT_STREQ(to_string(DistanceMetric::x), "x");
  EXPECT_STREQ(to_string(DistanceMetric::rise), "rise");
  EXPECT_STREQ(to_string(DistanceMetric::horizontal), "horizontal");
  EXPECT_STREQ(to_string(DistanceMetric::path), "path");
  EXPECT_STREQ(to_string(RunStatus::completed), "completed");
  EXPECT_STREQ(to_string(RunStatus::time_limit), "time_limit");
  EXPECT_STREQ(to_string(RunStatus::diverged), "diverged");
  EXPECT_STREQ(to_string(RunStatus::cancelled), "cancelled");
}

}  // namespace
}  // namespace eelab
