// Tests of models/rov_model: the 6-DOF ROV in Fossen's vector form (model-notes §2).
// Expected values come from the paper's printed matrices, from Fossen's formulas written out here
// (Rzyx, Tzyx, gvect, Kirchhoff's equations), from algebraic identities (skew symmetry of C,
// unit quaternions) and from finite differences (potential energy rate, Euler-angle rates).
// The simulated conservation laws are in tests/sim/rov_system_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "models/rov_model.hpp"

namespace eelab {
namespace {

constexpr double kPi = std::numbers::pi;

// Fossen (2011) eq. 2.18, written out: body → NED rotation of zyx Euler angles.
Eigen::Matrix3d fossen_rzyx(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta), cp = std::cos(psi),
               sp = std::sin(psi);
  Eigen::Matrix3d R;
  R << cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,  //
      sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,   //
      -st, ct * sf, ct * cf;
  return R;
}

// Fossen (2011) eq. 2.28: Euler-angle rates = T(φ, θ) [p q r].
Eigen::Matrix3d fossen_tzyx(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), tt = std::tan(theta);
  Eigen::Matrix3d T;
  T << 1, sf * tt, cf * tt, 0, cf, -sf, 0, sf / ct, cf / ct;
  return T;
}

Vector6d random_nu(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  Vector6d nu;
  for (int i = 0; i < 6; ++i) nu[i] = U(rng);
  return nu;
}

// Random Euler angles away from the θ = ±90° singularity of the Euler parametrisation.
Eigen::Vector3d random_euler(std::mt19937& rng) {
  std::uniform_real_distribution<double> roll(-kPi, kPi), pitch(-1.4, 1.4), yaw(-kPi, kPi);
  return {roll(rng), pitch(rng), yaw(rng)};
}

TEST(RovModel, PaperMassMatrixIsSymmetricPositiveDefinite) {
  // The matrix printed in sect. 5.2 is symmetric (exactly, as printed) and positive definite.
  const Matrix6d M = RovParams::paper_mass_matrix();
  EXPECT_EQ(M, M.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(M);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 1000.0);  // smallest ≈ 1950 (roll inertia 1964.2 minus couplings)
}

TEST(RovModel, PaperMassMatrixHasTheStructureOfModelNotes) {
  // model-notes §2: translational block 1.1 m I3 (= 3502.4), coupling −m S(r_g) upper right and
  // m S(r_g) lower left with m = 3184, r_g = [−0.00234, 0.00301, −0.02119]. The paper prints one
  // decimal, so the tolerance is the rounding, 0.05 (plus 1e-9).
  const RovParams P;
  const Matrix6d& M = P.M;
  EXPECT_LT((M.topLeftCorner<3, 3>() - 1.1 * P.mass_kg * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
            0.05 + 1e-9);
  EXPECT_LT((M.topRightCorner<3, 3>() + P.mass_kg * skew(P.rg_m)).cwiseAbs().maxCoeff(), 0.05 + 1e-9);
  EXPECT_LT((M.bottomLeftCorner<3, 3>() - P.mass_kg * skew(P.rg_m)).cwiseAbs().maxCoeff(), 0.05 + 1e-9);
}

TEST(RovModel, RejectsAnIndefiniteMassMatrix) {
  RovParams P;
  P.M(3, 3) = -1.0;
  EXPECT_THROW(RovModel{P}, std::invalid_argument);
}

TEST(RovModel, SkewIsTheCrossProduct) {
  // S(a) b = a × b (definition).
  std::mt19937 rng(3);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d a = random_nu(rng).head<3>(), b = random_nu(rng).head<3>();
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-14);
  }
}

class RovCoriolis : public ::testing::TestWithParam<CoriolisModel> {};

TEST_P(RovCoriolis, IsSkewSymmetricAndDoesNoWork) {
  // Fossen's m2c gives C = −Cᵀ, hence νᵀ C(ν) ν = 0 for every ν (the Coriolis-centripetal forces do
  // no work). Tolerance 1e-12 relative to ‖M‖ ‖ν‖³ (≈ 1e5 for these ν).
  RovParams P;
  P.coriolis = GetParam();
  const RovModel model(P);
  std::mt19937 rng(42);
  for (int k = 0; k < 50; ++k) {
    const Vector6d nu = random_nu(rng);
    const Matrix6d C = model.coriolis(nu);
    const double scale = P.M.norm() * std::pow(nu.norm(), 3);
    EXPECT_LT(std::abs(nu.dot(C * nu)), 1e-12 * scale);
    EXPECT_LT((C + C.transpose()).cwiseAbs().maxCoeff(), 1e-12 * P.M.norm() * nu.norm());
  }
}

TEST_P(RovCoriolis, MatchesKirchhoffsEquations) {
  // Second formulation (Kirchhoff): with the momenta p₁ = ∂T/∂ν₁, p₂ = ∂T/∂ν₂ of T = ½νᵀMν,
  //   C(ν)ν = [ν₂ × p₁ ; ν₂ × p₂ + ν₁ × p₁] ,
  // with M the full (symmetric) M, or M_RB = [[m I, −m S(r_g)], [m S(r_g), I_r]] for rigid_body.
  // Tolerance 1e-10 N on forces of order 1e4 N.
  RovParams P;
  P.coriolis = GetParam();
  const RovModel model(P);
  Matrix6d M = P.M;
  if (GetParam() == CoriolisModel::rigid_body) {
    M.topLeftCorner<3, 3>() = P.mass_kg * Eigen::Matrix3d::Identity();
    M.topRightCorner<3, 3>() = -P.mass_kg * skew(P.rg_m);
    M.bottomLeftCorner<3, 3>() = P.mass_kg * skew(P.rg_m);
  }
  std::mt19937 rng(43);
  for (int k = 0; k < 20; ++k) {
    const Vector6d nu = random_nu(rng);
    const Vector6d p = M * nu;
    const Eigen::Vector3d n1 = nu.head<3>(), n2 = nu.tail<3>(), p1 = p.head<3>(), p2 = p.tail<3>();
    Vector6d expected;
    expected.head<3>() = n2.cross(p1);
    expected.tail<3>() = n2.cross(p2) + n1.cross(p1);
    EXPECT_LT((model.coriolis(nu) * nu - expected).cwiseAbs().maxCoeff(), 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(Rov, RovCoriolis, ::testing::Values(CoriolisModel::full, CoriolisModel::rigid_body),
                         [](const ::testing::TestParamInfo<CoriolisModel>& i) {
                           return i.param == CoriolisModel::full ? std::string("full") : std::string("rigid_body");
                         });

TEST(RovModel, RestoringForcesMatchFossensGvect) {
  // Two independent formulations: RovModel::restoring (weight and buoyancy rotated into the body
  // frame, moments r × f, attitude from a quaternion) against restoring_euler (Fossen's gvect in
  // Euler angles), for random attitudes, neutral buoyancy (the paper) and W ≠ B (so the force rows
  // are exercised too). Tolerance 1e-9 N on forces of order 3e4 N (rounding).
  std::mt19937 rng(7);
  for (double b_over_w : {1.0, 0.9, 1.05}) {
    RovParams P;
    P.buoyancy_n = b_over_w * P.weight_n;
    const RovModel model(P);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d e = random_euler(rng);
      const Vector6d g = model.restoring(quaternion_from_euler(e[0], e[1], e[2]));
      const Vector6d ge = restoring_euler(P.weight_n, P.buoyancy_n, e[0], e[1], P.rg_m, P.rb_m);
      EXPECT_LT((g - ge).cwiseAbs().maxCoeff(), 1e-9) << "B/W = " << b_over_w << ", euler " << e.transpose();
    }
  }
  // Level attitude, neutral buoyancy: only the moments of the offset centres remain,
  // g = [0 0 0, −(y_g − y_b) W, (x_g − x_b) W, 0] (gvect with φ = θ = 0).
  const RovParams P;
  const Vector6d g0 = RovModel(P).restoring(Eigen::Vector4d(1, 0, 0, 0));
  const double W = P.weight_n;
  EXPECT_NEAR(g0[3], -(P.rg_m.y() - P.rb_m.y()) * W, 1e-9);
  EXPECT_NEAR(g0[4], (P.rg_m.x() - P.rb_m.x()) * W, 1e-9);
  EXPECT_LT(std::abs(g0[0]) + std::abs(g0[1]) + std::abs(g0[2]) + std::abs(g0[5]), 1e-9);
}

TEST(RovModel, RotationsAgreeBetweenEulerQuaternionAndFossen) {
  // rotation_from_quaternion(q(φ,θ,ψ)) = rotation_zyx(φ,θ,ψ) = Fossen's Rzyx written out; R is
  // orthonormal with det 1; the quaternion is normalised inside. Also at θ = ±90° exactly, where
  // the Euler parametrisation is singular but the rotation is not. Tolerance 1e-14.
  std::mt19937 rng(11);
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector3d e = random_euler(rng);
    if (k == 0) e[1] = kPi / 2;
    if (k == 1) e[1] = -kPi / 2;
    const Eigen::Matrix3d Rz = rotation_zyx(e[0], e[1], e[2]);
    const Eigen::Vector4d q = quaternion_from_euler(e[0], e[1], e[2]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((rotation_from_quaternion(q) - Rz).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((fossen_rzyx(e[0], e[1], e[2]) - Rz).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((rotation_from_quaternion(3.0 * q) - Rz).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((Rz.transpose() * Rz - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(Rz.determinant(), 1.0, 1e-14);
  }
}

TEST(RovModel, QuaternionEulerRoundTrip) {
  // euler_from_quaternion ∘ quaternion_from_euler = identity off the singularity (|θ| < 90°), and
  // −q gives the same angles (q and −q are the same rotation). Tolerance 1e-12 rad (asin loses
  // accuracy near ±90°; |θ| ≤ 1.4 here).
  std::mt19937 rng(13);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d e = random_euler(rng);
    const Eigen::Vector4d q = quaternion_from_euler(e[0], e[1], e[2]);
    EXPECT_LT((euler_from_quaternion(q) - e).cwiseAbs().maxCoeff(), 1e-12) << e.transpose();
    EXPECT_LT((euler_from_quaternion(-q) - e).cwiseAbs().maxCoeff(), 1e-12) << e.transpose();
  }
  // pose ∘ state_from_pose = identity on η, ν copied.
  Vector6d eta, nu;
  eta << 1, -2, 3, 0.3, -0.4, 2.0;
  nu << 0.1, 0.2, -0.3, 0.01, 0.02, -0.03;
  const Vector13d x = RovModel::state_from_pose(eta, nu);
  EXPECT_LT((RovModel::pose(x) - eta).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Vector6d(x.segment<6>(7)), nu);
}

TEST(RovModel, KinematicsMatchFossensEulerFormulation) {
  // η̇ = J(η) ν (Fossen eq. 2.40): ṗ = Rzyx ν₁, and the Euler angles of the quaternion move with
  // T(φ,θ) ν₂ (central difference of euler_from_quaternion(q ± h q̇), h = 1e-6: error ≈ 1e-10).
  // q̇ is tangent to the unit sphere (q·q̇ = 0). Tolerances 1e-12 m/s, 1e-8 rad/s, 1e-15.
  const RovModel model(RovParams{});
  std::mt19937 rng(17);
  const double h = 1e-6;
  for (int k = 0; k < 30; ++k) {
    const Eigen::Vector3d e = random_euler(rng);
    Vector6d eta;
    eta << 1.0, 2.0, -3.0, e;
    const Vector6d nu = random_nu(rng);
    const Vector13d x = RovModel::state_from_pose(eta, nu);
    Vector13d xdot;
    model.derivative(x, Vector6d::Zero(), xdot);
    EXPECT_LT((xdot.head<3>() - fossen_rzyx(e[0], e[1], e[2]) * nu.head<3>()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector4d q = x.segment<4>(3), qd = xdot.segment<4>(3);
    EXPECT_NEAR(q.dot(qd), 0.0, 1e-15);
    const Eigen::Vector3d rates = (euler_from_quaternion(q + h * qd) - euler_from_quaternion(q - h * qd)) / (2 * h);
    EXPECT_LT((rates - fossen_tzyx(e[0], e[1]) * nu.tail<3>()).cwiseAbs().maxCoeff(), 1e-8) << e.transpose();
  }
}

TEST(RovModel, DerivativeSatisfiesTheEquationOfMotion) {
  // M ν̇ + C(ν) ν + D ν + g(η) = τ (Fossen's vector form, model-notes §2) with g from gvect and C from
  // Kirchhoff's form, i.e. no term shared with derivative(). Tolerance 1e-8 N (forces ~ 1e4 N).
  RovParams P;
  const RovModel model(P);
  std::mt19937 rng(19);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d e = random_euler(rng);
    Vector6d eta;
    eta << 0.0, 0.0, 5.0, e;
    const Vector6d nu = random_nu(rng), tau = 1000.0 * random_nu(rng);
    Vector13d xdot;
    model.derivative(RovModel::state_from_pose(eta, nu), tau, xdot);
    const Vector6d nud = xdot.segment<6>(7);
    const Vector6d p = P.M * nu;
    Vector6d cnu;
    cnu.head<3>() = nu.tail<3>().cross(p.head<3>());
    cnu.tail<3>() = nu.tail<3>().cross(p.tail<3>()) + nu.head<3>().cross(p.head<3>());
    const Vector6d g = restoring_euler(P.weight_n, P.buoyancy_n, e[0], e[1], P.rg_m, P.rb_m);
    EXPECT_LT((P.M * nud + cnu + P.D * nu + g - tau).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(RovModel, PotentialEnergyRateIsTheRestoringPower) {
  // g(η) is the body-frame gradient of U: d/dt U(x(t)) = g · ν. d/dt by central difference along
  // the kinematics ẋ = [R ν₁; ½ q ⊗ ν₂; 0] (h = 1e-6; U is a difference of terms W z ≈ 6e4 J, so
  // the rounding is ≈ 2e-16 · 6e4 · 2 / 2h ≈ 1e-5 W, truncation ≈ 1e-7 W). Tolerance 1e-4 W on
  // rates of order 1e4 W (1e-8 relative).
  // Also with W ≠ B, so the height term is exercised.
  std::mt19937 rng(23);
  const double h = 1e-6;
  for (double b_over_w : {1.0, 1.02}) {
    RovParams P;
    P.buoyancy_n = b_over_w * P.weight_n;
    const RovModel model(P);
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d e = random_euler(rng);
      Vector6d eta;
      eta << 0.5, -0.5, 2.0, e;
      const Vector6d nu = random_nu(rng);
      const Vector13d x = RovModel::state_from_pose(eta, nu);
      Vector13d xdot;
      model.derivative(x, Vector6d::Zero(), xdot);
      Vector13d dir = Vector13d::Zero();
      dir.head<7>() = xdot.head<7>();  // kinematics only; ν is held fixed
      const double dU = (model.potential_energy(x + h * dir) - model.potential_energy(x - h * dir)) / (2 * h);
      const double gnu = model.restoring(x.segment<4>(3)).dot(nu);
      EXPECT_NEAR(dU, gnu, 1e-4) << "B/W = " << b_over_w;
    }
  }
}

TEST(RovModel, PotentialEnergyIsReferredToTheLevelOriginAndShowsThePrintedInstability) {
  // U = 0 at z = 0, level attitude (header); with W = B a pure heave changes nothing, with W ≠ B
  // U = (B − W) z (geometry). model-notes §2: as printed, the centre of buoyancy lies 0.22 m below
  // the centre of gravity, so the vehicle is statically unstable: upside down (roll 180°, every
  // body z flips sign) U = 2 W r_g,z − 2 B r_b,z ≈ −13.6 kJ, and since x_b > x_g the level
  // attitude is not even an equilibrium — a small positive pitch already lowers U.
  RovParams P;
  const RovModel model(P);
  Vector6d eta = Vector6d::Zero(), nu = Vector6d::Zero();
  EXPECT_NEAR(model.potential_energy(RovModel::state_from_pose(eta, nu)), 0.0, 1e-9);
  eta[2] = 3.0;
  EXPECT_NEAR(model.potential_energy(RovModel::state_from_pose(eta, nu)), 0.0, 1e-9);
  eta[2] = 0.0;
  eta[3] = kPi;  // upside down
  const double up = model.potential_energy(RovModel::state_from_pose(eta, nu));
  EXPECT_NEAR(up, 2 * P.weight_n * P.rg_m.z() - 2 * P.buoyancy_n * P.rb_m.z(), 1e-8);
  EXPECT_LT(up, -10000.0);  // ≈ −13.6 kJ: upside down is far below the level attitude
  eta[3] = 0.0;
  eta[4] = 0.05;  // ΔU ≈ W sinθ (x_g − x_b) + W (1 − cosθ)(z_g − z_b) ≈ −200 J
  EXPECT_LT(model.potential_energy(RovModel::state_from_pose(eta, nu)), -150.0);

  RovParams Q;
  Q.buoyancy_n = 1.1 * Q.weight_n;
  const RovModel heavy(Q);
  Vector6d eta2 = Vector6d::Zero();
  eta2[2] = 2.0;
  EXPECT_NEAR(heavy.potential_energy(RovModel::state_from_pose(eta2, nu)), (Q.buoyancy_n - Q.weight_n) * 2.0, 1e-8);
}

TEST(RovModel, InstantaneousEnergyBalance) {
  // d/dt (½ νᵀMν + U) = τ·ν − νᵀDν (header; follows from νᵀCν = 0 and dU/dt = g·ν), with the
  // left side by a central difference along the full ẋ (h = 1e-6; energies ~ 1e4 J, evaluated to
  // ~1e-12 relative, so rounding ≈ 1e-5 W). Tolerance 1e-4 W on powers of order 1e4 W.
  RovParams P;
  const RovModel model(P);
  std::mt19937 rng(29);
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d e = random_euler(rng);
    Vector6d eta;
    eta << 0.0, 0.0, 1.0, e;
    const Vector6d nu = random_nu(rng), tau = 2000.0 * random_nu(rng);
    const Vector13d x = RovModel::state_from_pose(eta, nu);
    Vector13d xdot;
    model.derivative(x, tau, xdot);
    auto energy = [&](const Vector13d& s) { return model.kinetic_energy(s.segment<6>(7)) + model.potential_energy(s); };
    const double dE = (energy(x + h * xdot) - energy(x - h * xdot)) / (2 * h);
    EXPECT_NEAR(dE, tau.dot(nu) - nu.dot(P.D * nu), 1e-4);
  }
}

TEST(RovModel, KineticEnergiesUseTheFullAndTheRigidBodyInertia) {
  // KE = ½ νᵀMν with the printed M; KE_rigid = ½ νᵀM_RB ν with M_RB = [[m I, −m S(r_g)], [m S(r_g), I_r]].
  // Their difference is the added mass 0.1 m I3 of the translational block, up to the printed
  // rounding of the coupling blocks (≤ 0.05 per entry): |ΔKE − ½·0.1 m |ν₁|²| ≤ ½·0.05·6·|ν|².
  const RovParams P;
  const RovModel model(P);
  std::mt19937 rng(31);
  for (int k = 0; k < 10; ++k) {
    const Vector6d nu = random_nu(rng);
    EXPECT_NEAR(model.kinetic_energy(nu), 0.5 * nu.dot(P.M * nu), 1e-9);
    const double added = model.kinetic_energy(nu) - model.kinetic_energy_rigid(nu);
    EXPECT_NEAR(added, 0.5 * 0.1 * P.mass_kg * nu.head<3>().squaredNorm(), 0.3 * nu.squaredNorm());
  }
}

}  // namespace
}  // namespace eelab
