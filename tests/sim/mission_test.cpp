// Mission figures (sim/mission.hpp): the formula of issue 16 on hand-made results, each expected
// value worked out by hand next to it.
#include "sim/mission.hpp"

#include <gtest/gtest.h>

using namespace eelab;

namespace {
RunResult made_result(double energy_positive_j, double energy_j, double distance_m, double mean_speed_m_s) {
  RunResult r;
  r.energy_positive_j = energy_positive_j;
  r.energy_j = energy_j;
  r.distance_m = distance_m;
  r.mean_speed_m_s = mean_speed_m_s;
  return r;
}
}  // namespace

TEST(Mission, IssueFormulaWithoutRegeneration) {
  // E+ = 20 J over d = 4 m at 0.5 m/s; 100 Wh, 5 W hotel, eta = 0.5:
  // e_p = 20 / 0.5 / 4 = 10 J/m, e_h = 5 / 0.5 = 10 J/m, range = 100*3600 / 20 = 18000 m,
  // endurance = 18000 / 0.5 = 36000 s, hotel share = 10 / 20 = 0.5.
  const MissionSpec m{100, 5, 0.5, false};
  const Endurance e = mission_endurance(m, made_result(20, 18, 4, 0.5));
  EXPECT_DOUBLE_EQ(e.propulsion_energy_j, 20);
  EXPECT_DOUBLE_EQ(e.propulsion_j_per_m, 10);
  ASSERT_TRUE(e.hotel_j_per_m && e.range_m && e.endurance_s && e.hotel_share);
  EXPECT_DOUBLE_EQ(*e.hotel_j_per_m, 10);
  EXPECT_DOUBLE_EQ(*e.total_j_per_m, 20);
  EXPECT_DOUBLE_EQ(*e.range_m, 18000);
  EXPECT_DOUBLE_EQ(*e.endurance_s, 36000);
  EXPECT_DOUBLE_EQ(*e.hotel_share, 0.5);
}

TEST(Mission, RegenerationUsesTheSignedEnergy) {
  // E = 18 J: e_p = 18 / 0.5 / 4 = 9 J/m, total 19 J/m, range = 360000 / 19 m.
  const MissionSpec m{100, 5, 0.5, true};
  const Endurance e = mission_endurance(m, made_result(20, 18, 4, 0.5));
  EXPECT_DOUBLE_EQ(e.propulsion_energy_j, 18);
  EXPECT_DOUBLE_EQ(e.propulsion_j_per_m, 9);
  EXPECT_DOUBLE_EQ(*e.range_m, 360000.0 / 19.0);
  EXPECT_DOUBLE_EQ(*e.hotel_share, 10.0 / 19.0);
}

TEST(Mission, NoHotelLoadIsPurePropulsion) {
  // hotel 0: range = 2 Wh * 3600 / (10 J / 1 / 5 m) = 7200 / 2 = 3600 m; share 0.
  const Endurance e = mission_endurance({2, 0, 1, false}, made_result(10, 10, 5, 0.25));
  EXPECT_DOUBLE_EQ(*e.range_m, 3600);
  EXPECT_DOUBLE_EQ(*e.endurance_s, 3600 / 0.25);
  EXPECT_DOUBLE_EQ(*e.hotel_share, 0);
}

TEST(Mission, NoRangeWhenTheRobotDidNotMoveOrGainedEnergy) {
  const MissionSpec m{100, 5, 0.5, false};
  EXPECT_FALSE(mission_endurance(m, made_result(20, 18, 0, 0)).range_m);
  EXPECT_FALSE(mission_endurance(m, made_result(20, 18, 4, 0)).hotel_j_per_m);
  // Regeneration with a net gain larger than the hotel load: e_p = -40/0.5/4 = -20, e_h = 0 -> total < 0.
  const Endurance gain = mission_endurance({100, 0, 0.5, true}, made_result(1, -40, 4, 0.5));
  EXPECT_DOUBLE_EQ(gain.propulsion_j_per_m, -20);
  EXPECT_FALSE(gain.range_m);
  EXPECT_FALSE(gain.endurance_s);
}
