// A sweep's stored runs put back on its grid by request hash (server/sweep_results.hpp).
#include "server/sweep_results.hpp"

#include <gtest/gtest.h>

#include "sweep/row_io.hpp"

using eelab::db::RunRecord;
using eelab::db::RunState;
using nlohmann::json;

namespace {

std::vector<eelab::sweep::Point> grid() {
  // 2 × 2 points; the first axis varies slowest.
  return eelab::sweep::expand(eelab::sweep::parse_sweep_spec(json::parse(R"({
    "base": {"robot": "snake", "solver": {"rtol": 1e-6, "atol": 1e-6}},
    "axes": [{"path": "links", "values": [3, 4]}, {"path": "gait.alpha_deg", "values": [10, 20]}]})")));
}

RunRecord run(const std::string& id, const std::string& hash, RunState status, double energy) {
  RunRecord r;
  r.id = id;
  r.request_hash = hash;
  r.status = status;
  r.summary.energy_j = energy;
  r.summary.cot = energy / 10;
  return r;
}

}  // namespace

TEST(SweepResults, MatchesRunsToPointsByHashInGridOrder) {
  const auto points = grid();
  ASSERT_EQ(points.size(), 4u);
  // Runs in another order than the grid's, one still running, one cancelled (no outcome), one
  // from another grid.
  const std::vector<RunRecord> runs = {
      run("r3", points[3].hash, RunState::completed, 3), run("r0", points[0].hash, RunState::diverged, 0),
      run("r2", points[2].hash, RunState::running, 2), run("r1", points[1].hash, RunState::cancelled, 1),
      run("rx", "0123456789abcdef", RunState::completed, 9)};
  const json doc = eelab::server::sweep_results_json(points, runs);
  EXPECT_EQ(doc["axes"],
            json::parse(R"([{"path": "links", "values": [3, 4]}, {"path": "gait.alpha_deg", "values": [10, 20]}])"));
  ASSERT_EQ(doc["rows"].size(), 2u);
  EXPECT_EQ(doc["rows"][0]["index"], 0);
  EXPECT_EQ(doc["rows"][0]["run_id"], "r0");
  EXPECT_EQ(doc["rows"][0]["status"], "diverged");
  EXPECT_EQ(doc["rows"][0]["point"], json::parse(R"({"links": 3, "gait.alpha_deg": 10})"));
  EXPECT_EQ(doc["rows"][1]["index"], 3);
  EXPECT_EQ(doc["rows"][1]["run_id"], "r3");
  EXPECT_EQ(doc["rows"][1]["point"], json::parse(R"({"links": 4, "gait.alpha_deg": 20})"));
  EXPECT_EQ(doc["rows"][1]["energy_j"], 3.0);
  EXPECT_EQ(doc["rows"][1]["cot"], 0.3);
  EXPECT_TRUE(doc["rows"][1]["time_s"].is_null());  // not in the summary: null, not 0
}

TEST(SweepResults, PointsWithTheSameRequestTakeOneRunEach) {
  // An axis that lists a value twice gives two points with one request hash.
  const auto points = eelab::sweep::expand(eelab::sweep::parse_sweep_spec(
      json::parse(R"({"base": {"robot": "snake"}, "axes": [{"path": "links", "values": [3, 3, 4]}]})")));
  ASSERT_EQ(points[0].hash, points[1].hash);
  const json one = eelab::server::sweep_results_json(points, {run("a", points[0].hash, RunState::completed, 1)});
  ASSERT_EQ(one["rows"].size(), 1u);
  EXPECT_EQ(one["rows"][0]["index"], 0);
  EXPECT_EQ(one["axes"][0]["values"], json::parse("[3, 4]"));
  const json two = eelab::server::sweep_results_json(
      points, {run("a", points[0].hash, RunState::completed, 1), run("b", points[0].hash, RunState::completed, 2)});
  ASSERT_EQ(two["rows"].size(), 2u);
  EXPECT_EQ(two["rows"][0]["run_id"], "a");
  EXPECT_EQ(two["rows"][1]["run_id"], "b");
  EXPECT_EQ(two["rows"][1]["index"], 1);
}

TEST(SweepResults, CsvHasOneColumnPerAxisAndReadsBackToTheSameNumbers) {
  const auto points = grid();
  RunRecord r = run("r1", points[1].hash, RunState::completed, 0.1 + 0.2);  // 0.30000000000000004
  r.message = "distance reached, \"quoted\"";
  const json doc = eelab::server::sweep_results_json(points, {r});
  const auto records = eelab::sweep::parse_csv(eelab::server::sweep_results_csv(doc));
  ASSERT_EQ(records.size(), 2u);
  const std::vector<std::string> header = {"index",
                                           "links",
                                           "gait.alpha_deg",
                                           "run_id",
                                           "status",
                                           "message",
                                           "time_s",
                                           "distance_m",
                                           "energy_j",
                                           "cot",
                                           "mean_power_w",
                                           "mean_speed_m_s",
                                           "energy_balance_residual"};
  EXPECT_EQ(records[0], header);
  const auto& row = records[1];
  EXPECT_EQ(row[0], "1");
  EXPECT_EQ(row[1], "3");
  EXPECT_EQ(row[2], "20");
  EXPECT_EQ(row[3], "r1");
  EXPECT_EQ(row[5], r.message);  // quoting round-trips
  EXPECT_EQ(row[6], "");         // null
  EXPECT_EQ(std::stod(row[8]), 0.1 + 0.2);
  EXPECT_EQ(std::stod(row[9]), (0.1 + 0.2) / 10);
}

TEST(SweepResults, CsvLeavesAnAxisEmptyWhereAPointHasNoSuchLabel) {
  // The paper's plan labels ROV points by thrust and snake points by links, pattern, ...
  eelab::sweep::Point rov = eelab::sweep::make_point(0, {{"thrust.tau[0]", 2000}}, json::parse(R"({"robot": "rov"})"));
  eelab::sweep::Point snake = eelab::sweep::make_point(1, {{"links", 5}}, json::parse(R"({"robot": "snake"})"));
  const json doc = eelab::server::sweep_results_json(
      {rov, snake}, {run("a", rov.hash, RunState::completed, 1), run("b", snake.hash, RunState::completed, 2)});
  const auto records = eelab::sweep::parse_csv(eelab::server::sweep_results_csv(doc));
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0][1], "thrust.tau[0]");
  EXPECT_EQ(records[0][2], "links");
  EXPECT_EQ(records[1][1], "2000");
  EXPECT_EQ(records[1][2], "");
  EXPECT_EQ(records[2][1], "");
  EXPECT_EQ(records[2][2], "5");
}
