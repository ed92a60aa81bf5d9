// Rank statistics against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "sweep/stats.hpp"

using namespace eelab::sweep;

TEST(Stats, RanksAverageTies) {
  EXPECT_EQ(ranks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(ranks({3, 1, 2}), (std::vector<double>{3, 1, 2}));
}

TEST(Stats, SpearmanKnownValues) {
  // Any strictly increasing relation has rho = 1, a decreasing one -1.
  std::vector<double> x, cube, neg;
  for (int i = 1; i <= 10; ++i) {
    x.push_back(i);
    cube.push_back(i * i * i);
    neg.push_back(-std::exp(i));
  }
  EXPECT_DOUBLE_EQ(spearman(x, cube), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, neg), -1.0);
  // No ties: rho = 1 - 6 sum d^2 / (n (n^2 - 1)); d = (-1, 1, -1, 1, 0) gives 1 - 24/120 = 0.8.
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, 1e-15);
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3}, {5, 5, 5})));
  EXPECT_TRUE(std::isnan(spearman({1}, {1})));
}

TEST(Stats, Median) {
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}
