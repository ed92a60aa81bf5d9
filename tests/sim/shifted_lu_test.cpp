// Tests of sim/shifted_lu: (μI − J) x = r solved by ShiftedLu against Eigen's dense solve of the
// full n×n matrix (an independent computation), for a real and a complex shift, with and without
// the second-order structure J = [[0, I], [Jq, Jv]], on random systems (fixed seeds).

#include <gtest/gtest.h>

#include <complex>
#include <random>

#include "sim/shifted_lu.hpp"

namespace eelab {
namespace {

using cd = std::complex<double>;

// A random J (n × n) with the second-order structure when m > 0; Jr = the rows ShiftedLu gets.
void random_jacobian(int n, int m, std::mt19937& rng, Eigen::MatrixXd& J, Eigen::MatrixXd& Jr) {
  std::normal_distribution<double> N(0.0, 50.0);
  J.setZero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) J(i, j) = N(rng);
  if (m > 0) {
    J.topRows(m).setZero();
    J.topRightCorner(m, m).setIdentity();
    Jr = J.bottomRows(m);
  } else {
    Jr = J;
  }
}

template <class S>
double worst_relative_error(int n, int m, S mu, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd J, Jr;
  random_jacobian(n, m, rng, J, Jr);
  ShiftedLu<S> lu;
  lu.resize(n, m);
  EXPECT_TRUE(lu.factor(mu, Jr));
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const Mat A = Mat::Identity(n, n) * mu - J.cast<S>();
  const auto dense = A.fullPivLu();
  double worst = 0.0;
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {  // several right-hand sides per factorisation
    Vec r(n);
    for (int i = 0; i < n; ++i) r(i) = S(N(rng)) + (trial == 2 ? S(1e3) : S(0));
    const Vec ref = dense.solve(r);
    Vec x = r;
    lu.solve(x.data());
    worst = std::max(worst, (x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(ShiftedLu, MatchesADenseSolveOfTheFullMatrix) {
  // Shifts of radau's magnitude (γ/h and (α − iβ)/h for h from 1 s to 1e-4 s), sizes of the
  // snake (m = n + 2 for 2..20 links) and of the ROV (no structure).
  for (const double h : {1.0, 1e-2, 1e-4}) {
    const double mr = 3.6378342527444960 / h;
    const cd mc = cd(2.6810828736277521, -3.0504301992474106) / h;
    for (const int m : {4, 12, 22}) {
      EXPECT_LT(worst_relative_error<double>(2 * m, m, mr, 7u * m), 1e-11) << "m " << m << " h " << h;
      EXPECT_LT(worst_relative_error<cd>(2 * m, m, mc, 11u * m), 1e-11) << "m " << m << " h " << h;
    }
    for (const int n : {1, 12, 13}) {
      EXPECT_LT(worst_relative_error<double>(n, 0, mr, 3u * n), 1e-11) << "n " << n << " h " << h;
      EXPECT_LT(worst_relative_error<cd>(n, 0, mc, 5u * n), 1e-11) << "n " << n << " h " << h;
    }
  }
}

TEST(ShiftedLu, ASingularMatrixIsReported) {
  // μ equal to an eigenvalue of J: J = diag(2, 5), μ = 5.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 2);
  J(0, 0) = 2, J(1, 1) = 5;
  ShiftedLu<double> lu;
  lu.resize(2, 0);
  EXPECT_FALSE(lu.factor(5.0, J));
  EXPECT_TRUE(lu.factor(4.0, J));
}

}  // namespace
}  // namespace eelab
