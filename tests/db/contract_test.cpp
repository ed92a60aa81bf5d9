// The summary columns come from the real documents of api/: a renamed field there shows here.
#include <gtest/gtest.h>

#include "api/presets.hpp"
#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "db/summary.hpp"

namespace eelab::db {
namespace {

RunResult sample_result() {
  RunResult r;
  r.status = RunStatus::completed;
  r.reached = true;
  r.message = "distance reached";
  r.time_s = 7.25;
  r.distance_m = 4.0;
  r.energy_j = 20.5;
  r.cot = 0.0805;
  r.mean_power_w = 2.75;
  r.mean_speed_m_s = 0.527;
  r.mass_kg = 6.597;
  r.audit.residual = 3.4e-8;
  return r;
}

TEST(SummaryContract, SnakeRequestAndResult) {
  nlohmann::json req = api::preset_snake();
  req["gait"]["alpha_deg"] = 33.0;
  req["solver"]["method"] = "rk45";
  const RunSpec spec = api::parse_run_request(req);
  const auto normalized = api::normalized_request(spec);
  EXPECT_EQ(robot_of_request(normalized), "snake");
  RunSummary s;
  summarize_request(normalized, s);
  EXPECT_EQ(s.links, spec.snake.params.links);
  EXPECT_EQ(s.pattern, "lateral");
  EXPECT_EQ(s.alpha_deg, 33.0);
  EXPECT_EQ(s.omega_deg_s, spec.snake.gait.omega_deg_s);
  EXPECT_EQ(s.delta_deg, spec.snake.gait.delta_deg);
  EXPECT_EQ(s.gamma_deg, spec.snake.gait.gamma_deg);
  EXPECT_EQ(s.solver_method, "rk45");
  EXPECT_EQ(s.rtol, spec.solver.rtol);
  EXPECT_FALSE(s.tau_x_n);

  const RunResult r = sample_result();
  summarize_result(api::result_json(spec, r), s);
  EXPECT_EQ(s.distance_m, r.distance_m);
  EXPECT_EQ(s.time_s, r.time_s);
  EXPECT_EQ(s.energy_j, r.energy_j);
  EXPECT_EQ(s.cot, r.cot);
  EXPECT_EQ(s.mean_power_w, r.mean_power_w);
  EXPECT_EQ(s.mean_speed_m_s, r.mean_speed_m_s);
  EXPECT_EQ(s.energy_balance_residual, r.audit.residual);
}

TEST(SummaryContract, RovRequestAndResultWithoutCot) {
  nlohmann::json req = api::preset_rov();
  const RunSpec spec = api::parse_run_request(req);
  const auto normalized = api::normalized_request(spec);
  EXPECT_EQ(robot_of_request(normalized), "rov");
  RunSummary s;
  summarize_request(normalized, s);
  EXPECT_EQ(s.tau_x_n, spec.rov.tau[0]);
  EXPECT_FALSE(s.links);
  EXPECT_FALSE(s.pattern);
  EXPECT_EQ(s.solver_method, "radau");  // the default method

  RunResult r = sample_result();
  r.cot.reset();  // zero distance: no COT
  r.distance_m = 0;
  summarize_result(api::result_json(spec, r), s);
  EXPECT_FALSE(s.cot);
  EXPECT_EQ(s.distance_m, 0.0);
}

}  // namespace
}  // namespace eelab::db
