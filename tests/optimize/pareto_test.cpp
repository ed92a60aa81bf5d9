// The non-dominated filter (optimize/pareto.hpp), checked against the definition point by point.
#include "optimize/pareto.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace eelab::optimize;

TEST(Pareto, HandMadeFront) {
  // (1,5) (2,3) (4,1) are non-dominated; (3,4) is dominated by (2,3); (2,3) again is a duplicate.
  const std::vector<std::vector<double>> pts = {{3, 4}, {4, 1}, {1, 5}, {2, 3}, {2, 3}};
  EXPECT_EQ(non_dominated(pts), (std::vector<std::size_t>{2, 3, 1}));
  EXPECT_TRUE(dominates({1, 1}, {1, 2}));
  EXPECT_FALSE(dominates({1, 2}, {1, 2}));
  EXPECT_FALSE(dominates({0, 3}, {1, 2}));
}

TEST(Pareto, RandomPointsAgainstTheDefinition) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> d(0, 20);  // small integers: many ties and duplicates
  for (int round = 0; round < 50; ++round) {
    std::vector<std::vector<double>> pts(40);
    for (auto& p : pts) p = {double(d(rng)), double(d(rng)), double(d(rng) % 5)};
    const auto front = non_dominated(pts);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      bool dominated = false, duplicate_before = false;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        bool no_worse = true, better = false;
        for (int k = 0; k < 3; ++k) {
          no_worse = no_worse && pts[j][k] <= pts[i][k];
          better = better || pts[j][k] < pts[i][k];
        }
        dominated = dominated || (no_worse && better);
        duplicate_before = duplicate_before || (j < i && pts[j] == pts[i]);
      }
      const bool in = std::find(front.begin(), front.end(), i) != front.end();
      EXPECT_EQ(in, !dominated && !duplicate_before) << "point " << i;
    }
    for (std::size_t k = 1; k < front.size(); ++k) EXPECT_LE(pts[front[k - 1]], pts[front[k]]);
  }
}
