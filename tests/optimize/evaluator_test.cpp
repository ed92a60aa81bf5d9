// The evaluator (optimize/evaluator.hpp): points from the unit cube, integer fields rounded,
// the cache by request hash, the budget, the evaluation tolerance, objective and constraint values.
#include "optimize/evaluator.hpp"

#include <gtest/gtest.h>

#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "sim/simulate.hpp"

using nlohmann::json;
using namespace eelab;
using namespace eelab::optimize;

namespace {
// A small, fast snake: 4 links over 0.3 m.
Problem small_problem(std::size_t budget) {
  Problem p = parse_problem(
      {{"base", {{"snake", {{"links", 4}}}, {"stop", {{"distance_m", 0.3}}}, {"output", {{"rate_hz", 0}}}}},
       {"vary", {{{"path", "gait.alpha_deg"}, {"min", 20}, {"max", 40}}, {{"path", "links"}, {"min", 3}, {"max", 6}}}},
       {"objective", "cot"},
       {"constraints", {{{"field", "mean_speed_m_s"}, {"min", 0.05}}}},
       {"max_evaluations", 10},
       {"evaluation_rtol", 1e-5}});
  p.max_evaluations = budget;
  return p;
}
}  // namespace

TEST(Evaluator, UnitCubeToRequestValues) {
  const Problem p = small_problem(10);
  Evaluator ev(p, {});
  // alpha = 20 + u (40 - 20); links = 3 + u (6 - 3) rounded: u = 0.5 -> 4.5 -> 5 (round half away).
  EXPECT_EQ(ev.values({0.25, 0.5}), (std::vector<double>{25, 5}));
  EXPECT_EQ(ev.values({0.0, 0.1}), (std::vector<double>{20, 3}));
  EXPECT_EQ(ev.values({1.5, -1}), (std::vector<double>{40, 3}));  // clamped to the box
  const auto s = ev.settings({25, 5});
  EXPECT_TRUE(s[1].second.is_number_integer());
}

TEST(Evaluator, CachesByRequestHashAndRecordsInOrder) {
  const Problem p = small_problem(10);
  Evaluator ev(p, {2, nullptr, {}, {}});
  // u = 0.40 and 0.45 of links give 4.2 and 4.35 -> both links 4: the same request, one run.
  const auto a = ev.evaluate({{0.5, 0.4}, {0.5, 0.45}, {0.0, 0.0}});
  ASSERT_EQ(a.size(), 3u);
  ASSERT_TRUE(a[0] && a[1] && a[2]);
  EXPECT_EQ(a[0], a[1]);
  EXPECT_EQ(ev.simulations(), 2u);
  EXPECT_EQ(ev.cache_hits(), 1u);
  EXPECT_EQ(a[0]->index, 0u);
  EXPECT_EQ(a[2]->index, 1u);
  // Asking again runs nothing.
  ev.evaluate({{0.5, 0.4}});
  EXPECT_EQ(ev.simulations(), 2u);
  EXPECT_EQ(ev.cache_hits(), 2u);

  // The evaluation is the request with the values set, at the evaluation tolerance, and its
  // result is what simulate() gives for that request (an independent run of the same request).
  const Evaluation& e = *a[0];
  EXPECT_EQ(e.request["gait"]["alpha_deg"], 30.0);
  EXPECT_EQ(e.request["snake"]["links"], 4);
  EXPECT_EQ(e.request["solver"]["rtol"], 1e-5);
  EXPECT_EQ(e.request["solver"]["atol"], 1e-5);
  const RunSpec spec = api::parse_run_request(e.request);
  const json again = api::result_json(spec, simulate(spec));
  EXPECT_EQ(e.request_hash, api::request_hash(spec));
  EXPECT_EQ(*e.objectives[0], again["cot"].get<double>());
  EXPECT_EQ(*e.constraints[0], again["mean_speed_m_s"].get<double>());
  EXPECT_EQ(e.feasible, again["mean_speed_m_s"].get<double>() >= 0.05 && again["status"] == "completed");
  EXPECT_EQ(ev.history().size(), 2u);
}

TEST(Evaluator, NeverRunsPastTheBudget) {
  const Problem p = small_problem(3);
  Evaluator ev(p, {2, nullptr, {}, {}});
  const auto a = ev.evaluate({{0.0, 0.0}, {0.3, 0.0}, {0.6, 0.0}, {1.0, 0.0}, {0.0, 0.0}});
  EXPECT_EQ(ev.simulations(), 3u);
  EXPECT_TRUE(a[0] && a[1] && a[2]);
  EXPECT_EQ(a[3], nullptr);  // past the budget
  EXPECT_EQ(a[4], a[0]);     // cached: no simulation needed
  EXPECT_EQ(ev.remaining(), 0u);
}

TEST(Evaluator, ConstraintViolationIsRelative) {
  // A constraint that cannot be met: speed >= 100 m/s. The search holds it to 100 (1 + m) with
  // the margin m = 1000 * evaluation_rtol = 1000 * 1e-5 = 0.01: violation = (101 - v) / 100.
  Problem p = small_problem(5);
  p.constraints[0].min = 100.0;
  Evaluator ev(p, {1, nullptr, {}, {}});
  const Evaluation* e = ev.evaluate({{0.5, 0.5}})[0];
  ASSERT_TRUE(e && e->constraints[0]);
  EXPECT_FALSE(e->feasible);
  EXPECT_DOUBLE_EQ(ev.constraint_margin(), 0.01);
  EXPECT_DOUBLE_EQ(e->violation, (101.0 - *e->constraints[0]) / 100.0);
  EXPECT_EQ(ev.best(), nullptr);
  EXPECT_FALSE(ev.history()[0].has_value());
}
