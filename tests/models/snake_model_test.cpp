// Tests of models/snake_model: the planar n-link snake robot in closed form (model-notes §1).
// Expected values come from the model's defining identities (K e = 0, V = K Kᵀ, D Kᵀ = A), from
// geometry (a connected chain whose links' CM mean is p), from finite differences, from analytic
// solutions of straight-line motion and from the rigid-body power balance. The agreement of the
// closed form with the Newton-Euler formulation is in snake_newton_euler_test.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "models/snake_model.hpp"
#include "tests/support/random_state.hpp"

namespace eelab {
namespace {

SnakeParams params_for(int n, double vx = 0.0, double vy = 0.0) {
  SnakeParams p;
  p.links = n;
  p.current_m_s = {vx, vy};
  return p;
}

// A random state: θ ∈ [−π, π], p ∈ [−2, 2], θ̇ ∈ [−1.5, 1.5] rad/s, ṗ ∈ [−0.5, 0.5] m/s.
Eigen::VectorXd random_state(int n, std::mt19937& rng) { return test::random_snake_state(n, rng); }

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(SnakeModel, RejectsFewerThanTwoLinks) { EXPECT_THROW(SnakeModel(params_for(1)), std::invalid_argument); }

TEST(SnakeModel, AAndDHaveThePapersStructure) {
  // model-notes §1: A[i,i] = A[i,i+1] = 1, D[i,i] = 1, D[i,i+1] = −1, (n−1)×n, zero elsewhere (exact).
  const int n = 6;
  const SnakeModel model(params_for(n));
  ASSERT_EQ(model.A().rows(), n - 1);
  ASSERT_EQ(model.A().cols(), n);
  for (int i = 0; i < n - 1; ++i)
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(model.A()(i, j), (j == i || j == i + 1) ? 1.0 : 0.0);
      EXPECT_EQ(model.D()(i, j), j == i ? 1.0 : (j == i + 1 ? -1.0 : 0.0));
    }
}

TEST(SnakeModel, KAnnihilatesOnesAndVEqualsKKt) {
  // K = Aᵀ(DDᵀ)⁻¹D, V = Aᵀ(DDᵀ)⁻¹A: K e = 0 (since D e = 0), V = K Kᵀ and D Kᵀ = A (algebraic
  // identities). Tolerance 1e-12 relative to the entries' scale (max|V| grows like n).
  for (int n : {2, 3, 5, 10, 20, 50}) {
    const SnakeModel model(params_for(n));
    const Eigen::MatrixXd& K = model.K();
    const Eigen::MatrixXd& V = model.V();
    ASSERT_EQ(K.rows(), n);
    ASSERT_EQ(K.cols(), n);
    const double scale = std::max(1.0, max_abs(V));
    EXPECT_LT((K * Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-12 * scale) << "n = " << n;
    EXPECT_LT(max_abs(V - K * K.transpose()), 1e-12 * scale) << "n = " << n;
    EXPECT_LT(max_abs(model.D() * K.transpose() - model.A()), 1e-12 * scale) << "n = " << n;
    EXPECT_LT(max_abs(V - V.transpose()), 1e-12 * scale) << "n = " << n;
  }
}

TEST(SnakeModel, TheLinearTimeKOperatorsEqualTheDenseProducts) {
  // snake_apply_Kt / snake_apply_K (the O(n) recurrences the model evaluates K·, Kᵀ· with, from
  // D Kᵀ = A and eᵀKᵀ = 0) against the dense K = Aᵀ(DDᵀ)⁻¹D on random vectors. Both are exact
  // in exact arithmetic; tolerance 1e-12 relative to the scale of the dense product.
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n : {2, 3, 5, 10, 32, 33, 50, 200}) {
    const SnakeModel model(params_for(n));
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd v(n), y(n);
      for (int i = 0; i < n; ++i) v[i] = U(rng);
      const Eigen::VectorXd kt = model.K().transpose() * v, k = model.K() * v;
      const double scale = std::max({1.0, kt.cwiseAbs().maxCoeff(), k.cwiseAbs().maxCoeff()});
      snake_apply_Kt(n, v.data(), y.data());
      EXPECT_LT((y - kt).cwiseAbs().maxCoeff(), 1e-12 * scale) << "Kᵀv, n = " << n;
      snake_apply_K(n, v.data(), y.data());
      EXPECT_LT((y - k).cwiseAbs().maxCoeff(), 1e-12 * scale) << "Kv, n = " << n;
    }
  }
}

TEST(SnakeModel, HandWrittenCholeskyEqualsEigenLlt) {
  // snake_cholesky_solve (used for M_θ up to SnakeModel::kSmallCholesky links; Eigen's LLT above)
  // against Eigen::LLT on random SPD matrices B Bᵀ + n I around the boundary and beyond, reading
  // only the lower triangle (the upper one is filled with NaN). Both are backward stable on a
  // well-conditioned matrix: solutions agree to 1e-12 relative. A matrix that is not positive
  // definite is reported (false).
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n : {1, 2, 5, 10, 31, SnakeModel::kSmallCholesky, SnakeModel::kSmallCholesky + 1, 40}) {
    Eigen::MatrixXd B(n, n);
    Eigen::VectorXd b(n);
    for (int j = 0; j < n; ++j) {
      b[j] = U(rng);
      for (int i = 0; i < n; ++i) B(i, j) = U(rng);
    }
    const Eigen::MatrixXd M = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd x_ref = M.llt().solve(b);
    Eigen::MatrixXd L = M;
    L.triangularView<Eigen::StrictlyUpper>().setConstant(std::numeric_limits<double>::quiet_NaN());
    Eigen::VectorXd x(n);
    ASSERT_TRUE(snake_cholesky_solve(n, L.data(), b.data(), x.data())) << "n = " << n;
    EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-12 * x_ref.cwiseAbs().maxCoeff()) << "n = " << n;
    EXPECT_LT((M * x - b).cwiseAbs().maxCoeff(), 1e-12 * b.cwiseAbs().maxCoeff() * n) << "n = " << n;
    // in place (x aliasing b)
    L = M;
    Eigen::VectorXd xb = b;
    ASSERT_TRUE(snake_cholesky_solve(n, L.data(), xb.data(), xb.data()));
    EXPECT_EQ(xb, x);
  }
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, −1
  Eigen::Vector2d b(1.0, 1.0), x;
  EXPECT_FALSE(snake_cholesky_solve(2, indefinite.data(), b.data(), x.data()));
}

TEST(SnakeModel, FusedFluidPowerEqualsFluidPowerOfTheSameState) {
  // accelerations_and_fluid_power returns the accelerations of accelerations() (same code: exact)
  // and fluid_power(x, acc) of them as a by-product (same formula from the same intermediate
  // values; tolerance 1e-14 relative). Both mass-matrix factorisations (n ≤ 32 and n > 32), with
  // and without current.
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n : {2, 5, 10, 20, SnakeModel::kSmallCholesky, SnakeModel::kSmallCholesky + 1, 50}) {
    for (const auto& cur : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.2)}) {
      const SnakeModel model(params_for(n, cur.x(), cur.y()));
      SnakeWorkspace ws(n);
      for (int trial = 0; trial < 3; ++trial) {
        const Eigen::VectorXd x = random_state(n, rng);
        Eigen::VectorXd u(n - 1);
        for (int k = 0; k < n - 1; ++k) u[k] = U(rng);
        Eigen::VectorXd acc(n + 2), acc_fused(n + 2);
        model.accelerations(x, u, ws, acc);
        const double p_fused = model.accelerations_and_fluid_power(x, u, ws, acc_fused);
        EXPECT_EQ(acc_fused, acc) << "n = " << n;
        const double p = model.fluid_power(x, acc, ws);
        EXPECT_NEAR(p_fused, p, 1e-14 * std::max(1.0, std::abs(p))) << "n = " << n;
      }
    }
  }
}

TEST(SnakeModel, LinkPositionsFormAConnectedChainAroundTheCm) {
  // Geometry: link i (CM (X_i, Y_i), direction θ_i, half length l) ends where link i+1 begins,
  //   (X_i, Y_i) + l (cos θ_i, sin θ_i) = (X_{i+1}, Y_{i+1}) − l (cos θ_{i+1}, sin θ_{i+1}),
  // so link n is the head; the mean of the link CMs is p (equal link masses). Tolerance 1e-12 m.
  std::mt19937 rng(12345);
  for (int n : {2, 3, 5, 10, 20}) {
    const SnakeModel model(params_for(n));
    const double l = model.params().half_length();
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd x = random_state(n, rng);
      Eigen::VectorXd X(n), Y(n);
      model.link_positions(x, X, Y);
      for (int i = 0; i + 1 < n; ++i) {
        EXPECT_NEAR(X[i] + l * std::cos(x[i]), X[i + 1] - l * std::cos(x[i + 1]), 1e-12);
        EXPECT_NEAR(Y[i] + l * std::sin(x[i]), Y[i + 1] - l * std::sin(x[i + 1]), 1e-12);
      }
      EXPECT_NEAR(X.mean(), x[n], 1e-12) << "n = " << n;
      EXPECT_NEAR(Y.mean(), x[n + 1], 1e-12) << "n = " << n;
    }
  }
}

TEST(SnakeModel, LinkVelocitiesAreTheTimeDerivativeOfLinkPositions) {
  // Ẋ, Ẏ against a central difference of X(θ, p), Y(θ, p) along (θ̇, ṗ), h = 1e-6: truncation
  // ~ h² |d³X| ≈ 1e-12, rounding ~ 1e-16 · 2 m / h ≈ 1e-10. Tolerance 1e-8 m/s.
  std::mt19937 rng(777);
  const double h = 1e-6;
  for (int n : {2, 5, 10, 20}) {
    const SnakeModel model(params_for(n));
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd x = random_state(n, rng);
      Eigen::VectorXd dir = Eigen::VectorXd::Zero(2 * n + 4);
      dir.head(n + 2) = x.segment(n + 2, n + 2);
      Eigen::VectorXd Xp(n), Yp(n), Xm(n), Ym(n), Xd(n), Yd(n);
      model.link_positions(x + h * dir, Xp, Yp);
      model.link_positions(x - h * dir, Xm, Ym);
      model.link_velocities(x, Xd, Yd);
      EXPECT_LT(((Xp - Xm) / (2 * h) - Xd).cwiseAbs().maxCoeff(), 1e-8) << "n = " << n;
      EXPECT_LT(((Yp - Ym) / (2 * h) - Yd).cwiseAbs().maxCoeff(), 1e-8) << "n = " << n;
      // and the CM velocity is the mean of the link velocities
      EXPECT_NEAR(Xd.mean(), x[2 * n + 2], 1e-12);
      EXPECT_NEAR(Yd.mean(), x[2 * n + 3], 1e-12);
    }
  }
}

TEST(SnakeModel, StateFromJointsInvertsJointsAndHeading) {
  // state_from_joints solves [D; eᵀ/n] θ = [φ; θ̄]: Dθ = φ (φ_i = θ_i − θ_{i+1}) and mean θ = θ̄,
  // likewise for the rates; p and ṗ are copied. Tolerance 1e-12 (a small well-conditioned solve).
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n : {2, 3, 5, 10, 20}) {
    const SnakeModel model(params_for(n));
    Eigen::VectorXd phi(n - 1), phid(n - 1);
    for (int k = 0; k < n - 1; ++k) {
      phi[k] = U(rng);
      phid[k] = 2 * U(rng);
    }
    const double heading = 0.7 * U(rng), heading_rate = U(rng);
    const Eigen::Vector2d p(U(rng), U(rng)), pd(U(rng), U(rng));
    const Eigen::VectorXd x = model.state_from_joints(phi, phid, heading, heading_rate, p, pd);
    ASSERT_EQ(x.size(), 2 * n + 4);
    const Eigen::VectorXd theta = x.head(n), td = x.segment(n + 2, n);
    for (int i = 0; i < n - 1; ++i) {
      EXPECT_NEAR(theta[i] - theta[i + 1], phi[i], 1e-12);
      EXPECT_NEAR(td[i] - td[i + 1], phid[i], 1e-12);
    }
    EXPECT_NEAR(theta.mean(), heading, 1e-12);
    EXPECT_NEAR(td.mean(), heading_rate, 1e-12);
    EXPECT_NEAR(model.heading(x), heading, 1e-12);
    EXPECT_EQ(x[n], p.x());
    EXPECT_EQ(x[n + 1], p.y());
    EXPECT_EQ(x[2 * n + 2], pd.x());
    EXPECT_EQ(x[2 * n + 3], pd.y());
    Eigen::VectorXd phi2(n - 1), phid2(n - 1);
    model.joints(x, phi2, phid2);
    EXPECT_LT((phi2 - phi).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((phid2 - phid).cwiseAbs().maxCoeff(), 1e-12);
    // v̄_t = ṗx cos θ̄ + ṗy sin θ̄ (model-notes §1)
    EXPECT_NEAR(model.forward_velocity(x), pd.x() * std::cos(heading) + pd.y() * std::sin(heading), 1e-12);
  }
}

// A straight snake (all θ_i = ψ) translating with velocity v and no rotation.
Eigen::VectorXd straight_state(int n, double psi, const Eigen::Vector2d& v) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n + 4);
  x.head(n).setConstant(psi);
  x[2 * n + 2] = v.x();
  x[2 * n + 3] = v.y();
  return x;
}

TEST(SnakeModel, KineticEnergiesOfAStraightTranslatingSnake) {
  // Analytic: every link moves with v, so KE_rigid = ½ n m |v|²; the added mass sees only the
  // normal component v_n = −sin ψ vx + cos ψ vy: KE_added = ½ n µn v_n². Tolerance 1e-13 J.
  const int n = 7;
  const SnakeModel model(params_for(n));
  SnakeWorkspace ws(n);
  const double m = model.params().link_mass_kg, mu = model.params().mu_n;
  const double psi = 0.4;
  const Eigen::Vector2d v(0.3, -0.2);
  const Eigen::VectorXd x = straight_state(n, psi, v);
  EXPECT_NEAR(model.kinetic_energy_rigid(x, ws), 0.5 * n * m * v.squaredNorm(), 1e-13);
  const double vn = -std::sin(psi) * v.x() + std::cos(psi) * v.y();
  EXPECT_NEAR(model.kinetic_energy_added(x, ws), 0.5 * n * mu * vn * vn, 1e-13);
  // A pure spin of a straight snake (θ̇_i = ω, p fixed): link i's CM is at distance r_i from the CM,
  // KE_rigid = ½ m ω² Σ r_i² + ½ n J ω² with r_i = 2l |i − (n+1)/2| (geometry).
  Eigen::VectorXd xs = straight_state(n, psi, Eigen::Vector2d::Zero());
  const double w = 0.8, l = model.params().half_length();
  xs.segment(n + 2, n).setConstant(w);
  double r2 = 0.0;
  for (int i = 1; i <= n; ++i) r2 += std::pow(2 * l * (i - 0.5 * (n + 1)), 2);
  EXPECT_NEAR(model.kinetic_energy_rigid(xs, ws),
              0.5 * m * w * w * r2 + 0.5 * n * model.params().link_inertia() * w * w, 1e-13);
}

TEST(SnakeModel, StraightSnakeInTangentialMotionFeelsOnlyTangentialDrag) {
  // θ = 0, ṗ = (v, 0), θ̇ = 0, u = 0: no added mass along the links, so every link decelerates by
  // its tangential drag (eq. 6 + 7): p̈x = −c_t (v + |v| v) / m, p̈y = 0, θ̈ = 0 (by symmetry).
  // The power to the fluid is the drag power n c_t (v² + |v| v²). Tolerance 1e-12 (relative).
  const int n = 5;
  const SnakeModel model(params_for(n));
  SnakeWorkspace ws(n);
  const double ct = model.params().ct, m = model.params().link_mass_kg;
  for (double v : {0.4, -0.3}) {
    const Eigen::VectorXd x = straight_state(n, 0.0, Eigen::Vector2d(v, 0.0));
    Eigen::VectorXd acc(n + 2);
    model.accelerations(x, Eigen::VectorXd::Zero(n - 1), ws, acc);
    EXPECT_NEAR(acc[n], -ct * (v + std::abs(v) * v) / m, 1e-12);
    EXPECT_NEAR(acc[n + 1], 0.0, 1e-12);
    EXPECT_LT(acc.head(n).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(model.fluid_power(x, acc, ws), n * ct * (v * v + std::abs(v) * v * v), 1e-12);
  }
}

TEST(SnakeModel, StraightSnakeInNormalMotionFeelsNormalDragAndAddedMass) {
  // θ = 0, ṗ = (0, v): the normal drag −c_n(v + |v|v) per link acts on m + µn per link (added
  // mass in the normal direction): p̈y = −c_n (v + |v| v)/(m + µn), p̈x = 0, θ̈ = 0. Tolerance 1e-12.
  const int n = 6;
  const SnakeModel model(params_for(n));
  SnakeWorkspace ws(n);
  const double cn = model.params().cn, m = model.params().link_mass_kg, mu = model.params().mu_n;
  const double v = 0.25;
  const Eigen::VectorXd x = straight_state(n, 0.0, Eigen::Vector2d(0.0, v));
  Eigen::VectorXd acc(n + 2);
  model.accelerations(x, Eigen::VectorXd::Zero(n - 1), ws, acc);
  EXPECT_NEAR(acc[n + 1], -cn * (v + v * v) / (m + mu), 1e-12);
  EXPECT_NEAR(acc[n], 0.0, 1e-12);
  EXPECT_LT(acc.head(n).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SnakeModel, StraightSnakeAtRestInACurrentIsDraggedAlong) {
  // At rest in a current (Vx, Vy) with θ = 0: relative velocity −V, drag c_t(Vx + |Vx|Vx) along x and
  // c_n(Vy + |Vy|Vy) along y per link; θ̇ = 0 so the current term of the added mass vanishes:
  // p̈x = c_t(Vx + |Vx|Vx)/m, p̈y = c_n(Vy + |Vy|Vy)/(m + µn). Tolerance 1e-12.
  const int n = 4;
  const double Vx = 0.2, Vy = -0.1;
  const SnakeModel model(params_for(n, Vx, Vy));
  SnakeWorkspace ws(n);
  const auto& P = model.params();
  Eigen::VectorXd acc(n + 2);
  model.accelerations(straight_state(n, 0.0, Eigen::Vector2d::Zero()), Eigen::VectorXd::Zero(n - 1), ws, acc);
  EXPECT_NEAR(acc[n], P.ct * (Vx + std::abs(Vx) * Vx) / P.link_mass_kg, 1e-12);
  EXPECT_NEAR(acc[n + 1], P.cn * (Vy + std::abs(Vy) * Vy) / (P.link_mass_kg + P.mu_n), 1e-12);
  EXPECT_LT(acc.head(n).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SnakeModel, ZeroInputAtRestStaysAtRest) {
  // Equilibrium: no velocity, no current, no torque ⇒ all accelerations are zero (exactly, up to rounding).
  std::mt19937 rng(5);
  for (int n : {2, 5, 20}) {
    const SnakeModel model(params_for(n));
    SnakeWorkspace ws(n);
    Eigen::VectorXd x = random_state(n, rng);
    x.segment(n + 2, n + 2).setZero();
    Eigen::VectorXd acc(n + 2);
    model.accelerations(x, Eigen::VectorXd::Zero(n - 1), ws, acc);
    EXPECT_LT(acc.cwiseAbs().maxCoeff(), 1e-14) << "n = " << n;
  }
}

TEST(SnakeModel, DerivativeStacksVelocitiesAndAccelerations) {
  // ẋ = [θ̇; ṗ; θ̈; p̈] with [θ̈; p̈] = accelerations(x, u) (the state layout of snake_model.hpp).
  std::mt19937 rng(8);
  const int n = 5;
  const SnakeModel model(params_for(n, 0.1, 0.05));
  SnakeWorkspace ws(n);
  const Eigen::VectorXd x = random_state(n, rng);
  const Eigen::VectorXd u = Eigen::VectorXd::Random(n - 1);
  Eigen::VectorXd xdot(2 * n + 4), acc(n + 2);
  model.derivative(x, u, ws, xdot);
  model.accelerations(x, u, ws, acc);
  EXPECT_EQ(xdot.head(n + 2), x.segment(n + 2, n + 2));
  EXPECT_EQ(xdot.tail(n + 2), acc);
}

TEST(SnakeModel, ActuatorPowerEqualsRigidKineticEnergyRatePlusFluidPower) {
  // Rigid-body power balance (the joint constraint forces do no work): for every state and input
  //   Σ u_i φ̇_i = d/dt KE_rigid + P_fluid ,  P_fluid = fluid_power(x, accelerations(x, u)),
  // with d/dt KE_rigid from a central difference along ẋ (h = 1e-6; error ~ 1e-10 · scale).
  // Tolerance 1e-7 relative to the largest of the three terms. Also with an ocean current.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double h = 1e-6;
  for (int n : {2, 3, 5, 10, 20}) {
    for (const auto& cur : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.2)}) {
      const SnakeModel model(params_for(n, cur.x(), cur.y()));
      SnakeWorkspace ws(n);
      for (int trial = 0; trial < 4; ++trial) {
        const Eigen::VectorXd x = random_state(n, rng);
        Eigen::VectorXd u(n - 1);
        for (int k = 0; k < n - 1; ++k) u[k] = U(rng);
        Eigen::VectorXd xdot(2 * n + 4);
        model.derivative(x, u, ws, xdot);
        const Eigen::VectorXd acc = xdot.tail(n + 2);
        const double p_fluid = model.fluid_power(x, acc, ws);
        const double dke =
            (model.kinetic_energy_rigid(x + h * xdot, ws) - model.kinetic_energy_rigid(x - h * xdot, ws)) / (2 * h);
        Eigen::VectorXd phi(n - 1), phid(n - 1);
        model.joints(x, phi, phid);
        const double p_act = u.dot(phid);
        const double scale = std::max({std::abs(p_act), std::abs(dke), std::abs(p_fluid), 1e-3});
        EXPECT_NEAR(p_act, dke + p_fluid, 1e-7 * scale) << "n = " << n << ", current " << cur.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace eelab
