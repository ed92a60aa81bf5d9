// The result document (api/run_result_json.hpp).
#include "api/run_result_json.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "api/run_request_json.hpp"
#include "sim/simulate.hpp"

using namespace eelab;
using namespace eelab::api;
using nlohmann::json;

TEST(RunResultJson, SnakeDocumentHasEveryField) {
  RunSpec spec =
      parse_run_request({{"snake", {{"links", 3}}}, {"stop", {{"distance_m", 0.2}}}, {"solver", {{"rtol", 1e-6}}}});
  const RunResult r = simulate(spec);
  const auto j = result_json(spec, r);
  for (const char* k : {"status",
                        "reached",
                        "message",
                        "time_s",
                        "distance_m",
                        "energy_j",
                        "energy_abs_j",
                        "energy_positive_j",
                        "cot",
                        "mean_power_w",
                        "mean_speed_m_s",
                        "max_speed_m_s",
                        "energy_balance_residual",
                        "solver",
                        "final",
                        "version",
                        "cycle_energy_j",
                        "cycle_power_w",
                        "per_joint_energy_j",
                        "request_hash"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["per_joint_energy_j"].size(), 2u);
  // COT = E / (n m g d), paper eq. (28)
  EXPECT_NEAR(j["cot"].get<double>(), r.energy_j / (3 * 0.6597 * 9.81 * r.distance_m), 1e-15);
  // Same request, same document (no wall time in it).
  EXPECT_EQ(result_json(spec, simulate(spec)).dump(), j.dump());
}

TEST(RunResultJson, RovDocumentAndCsv) {
  RunSpec spec = parse_run_request({{"robot", "rov"}, {"stop", {{"distance_m", 0.5}}}, {"output", {{"rate_hz", 10}}}});
  const RunResult r = simulate(spec);
  const auto j = result_json(spec, r);
  EXPECT_TRUE(j.contains("max_surge_m_s"));
  EXPECT_EQ(j["per_dof_energy_j"].size(), 6u);
  EXPECT_TRUE(j["final"].contains("pitch_deg"));
  std::ostringstream csv;
  write_samples_csv(csv, r.samples);
  const std::string text = csv.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,speed_m_s,power_w,energy_j,distance_m");
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), r.samples.size() + 1);
}

TEST(RunResultJson, EnduranceFollowsTheIssueFormulaFromTheDocumentsOwnFields) {
  // Issue 16: e_p = E / eta / d (E = energy_positive_j, or energy_j with regeneration),
  // e_h = hotel_w / mean_speed_m_s, range = battery_wh * 3600 / (e_p + e_h), endurance = range / v.
  // Computed here from the result document's own numbers, not from sim/mission.
  for (const bool regen : {false, true}) {
    const json mission = {
        {"battery_wh", 80}, {"hotel_w", 3.5}, {"propulsion_efficiency", 0.4}, {"regeneration", regen}};
    const RunSpec spec = parse_run_request({{"snake", {{"links", 4}}},
                                            {"stop", {{"distance_m", 0.3}}},
                                            {"solver", {{"rtol", 1e-6}}},
                                            {"output", {{"rate_hz", 0}}},
                                            {"mission", mission}});
    const json j = result_json(spec, simulate(spec));
    ASSERT_EQ(j["status"], "completed");
    ASSERT_TRUE(j.contains("endurance")) << j.dump();
    const json& e = j["endurance"];
    const double E = regen ? j["energy_j"].get<double>() : j["energy_positive_j"].get<double>();
    const double d = j["distance_m"].get<double>(), v = j["mean_speed_m_s"].get<double>();
    const double ep = E / 0.4 / d, eh = 3.5 / v, range = 80 * 3600 / (ep + eh);
    // Same operations in a different order: agreement to a few ulps.
    EXPECT_NEAR(e["propulsion_energy_j"].get<double>(), E, 0);
    EXPECT_NEAR(e["propulsion_j_per_m"].get<double>(), ep, 1e-12 * ep);
    EXPECT_NEAR(e["hotel_j_per_m"].get<double>(), eh, 1e-12 * eh);
    EXPECT_NEAR(e["range_m"].get<double>(), range, 1e-12 * range);
    EXPECT_NEAR(e["endurance_s"].get<double>(), range / v, 1e-12 * range / v);
    EXPECT_NEAR(e["hotel_share"].get<double>(), eh / (ep + eh), 1e-12);
  }
  // Without a mission there is no endurance.
  const RunSpec plain =
      parse_run_request({{"snake", {{"links", 3}}}, {"stop", {{"distance_m", 0.2}}}, {"solver", {{"rtol", 1e-6}}}});
  EXPECT_FALSE(result_json(plain, simulate(plain)).contains("endurance"));
}
