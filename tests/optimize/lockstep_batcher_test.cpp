// The lockstep batcher (optimize/lockstep_batcher.hpp): rounds hold one point of every member
// still running, in member order; every member gets its own value; stop() ends every member.
#include "optimize/lockstep_batcher.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace eelab::optimize;

TEST(LockstepBatcher, RoundsInMemberOrderAndValuesToTheirMembers) {
  // Member k asks for points (k, i) for i < 3 + 2k: members drop out after 3, 5 and 7 points.
  const std::size_t members = 3;
  std::vector<std::vector<std::vector<double>>> rounds;
  LockstepBatcher b(members, [&](const std::vector<std::vector<double>>& pts) {
    rounds.push_back(pts);
    std::vector<double> v;
    for (const auto& p : pts) v.push_back(100 * p[0] + p[1]);  // the value encodes the point
    return v;
  });
  std::vector<std::vector<double>> got(members);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < members; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 3 + 2 * static_cast<int>(k); ++i) {
        const auto v = b.evaluate(k, {double(k), double(i)});
        if (!v) break;
        got[k].push_back(*v);
      }
      b.finish(k);
    });
  b.run();
  for (auto& t : threads) t.join();
  // 7 rounds: 3 with all three members, 2 with members 1 and 2, 2 with member 2 alone.
  ASSERT_EQ(rounds.size(), 7u);
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    const std::size_t expected = r < 3 ? 3 : r < 5 ? 2 : 1;
    ASSERT_EQ(rounds[r].size(), expected) << "round " << r;
    for (std::size_t i = 0; i < rounds[r].size(); ++i) {
      EXPECT_EQ(rounds[r][i][0], double(members - expected + i));  // member order
      EXPECT_EQ(rounds[r][i][1], double(r));
    }
  }
  for (std::size_t k = 0; k < members; ++k) {
    ASSERT_EQ(got[k].size(), 3 + 2 * k);
    for (std::size_t i = 0; i < got[k].size(); ++i) EXPECT_EQ(got[k][i], 100.0 * k + i);
  }
}

TEST(LockstepBatcher, StopEndsEveryMember) {
  const std::size_t members = 2;
  int rounds = 0;
  LockstepBatcher* self = nullptr;
  LockstepBatcher b(members, [&](const std::vector<std::vector<double>>& pts) {
    if (++rounds == 2) self->stop();
    return std::vector<double>(pts.size(), 1.0);
  });
  self = &b;
  std::vector<int> answered(members, 0);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < members; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 1000; ++i) {  // would ask 1000 points; the stop ends it after 2 rounds
        if (!b.evaluate(k, {0.0})) break;
        ++answered[k];
      }
      b.finish(k);
    });
  b.run();
  for (auto& t : threads) t.join();
  EXPECT_EQ(rounds, 2);
  EXPECT_EQ(answered, (std::vector<int>{2, 2}));
}
