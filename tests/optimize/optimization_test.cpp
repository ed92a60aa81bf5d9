// Whole optimizations (optimize/optimization.hpp) on a small real problem: a 4-link snake over
// 0.5 m. The reference values come from an independent grid run through the sweep engine, and
// from simulate() on the reported request.
#include "optimize/optimization.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "api/run_request_json.hpp"
#include "api/run_result_json.hpp"
#include "optimize/pareto.hpp"
#include "sim/simulate.hpp"
#include "sweep/engine.hpp"
#include "sweep/grid.hpp"

using nlohmann::json;
using namespace eelab;
using namespace eelab::optimize;

namespace {

const json kBase = {{"snake", {{"links", 4}}},
                    {"gait", {{"pattern", "lateral"}}},
                    {"stop", {{"distance_m", 0.5}}},
                    {"output", {{"rate_hz", 0}}}};

json single_problem() {
  return {{"base", kBase},
          {"vary",
           {{{"path", "gait.alpha_deg"}, {"min", 10}, {"max", 60}},
            {{"path", "gait.omega_deg_s"}, {"min", 30}, {"max", 210}}}},
          {"objective", "cot"},
          {"constraints", {{{"field", "mean_speed_m_s"}, {"min", 0.15}}}},
          {"max_evaluations", 80},
          {"seed", 3}};
}

}  // namespace

TEST(Optimization, BeatsTheGridMeetsTheConstraintAndReSimulates) {
  const Problem p = parse_problem(single_problem());
  OptimizationOptions o;
  o.jobs = 2;
  const json out = run_optimization(p, o);
  ASSERT_TRUE(out["best"].is_object()) << out.dump();
  const json& best = out["best"];
  const double alpha = best["x"]["gait.alpha_deg"], omega = best["x"]["gait.omega_deg_s"];
  EXPECT_GE(alpha, 10);
  EXPECT_LE(alpha, 60);
  EXPECT_GE(omega, 30);
  EXPECT_LE(omega, 210);
  EXPECT_TRUE(best["meets_constraints"].get<bool>());
  // The search held the constraint with the margin 1000 * 1e-6 = 1e-3 (optimize/evaluator.hpp):
  // the evaluation the best came from has a speed of at least 0.15 * 1.001 (read from the
  // stored evaluation's request, run again here at the evaluation tolerance).
  {
    json req = best["request"];
    req["solver"]["rtol"] = 1e-6;
    req["solver"]["atol"] = 1e-6;
    const RunSpec es = api::parse_run_request(req);
    EXPECT_GE(simulate(es).mean_speed_m_s, 0.15 * 1.001);
  }
  EXPECT_GE(best["result"]["mean_speed_m_s"].get<double>(), 0.15);
  EXPECT_LE(out["summary"]["evaluations"].get<std::size_t>(), 80u);
  EXPECT_EQ(out["evaluations"].size(), out["history"].size());

  // The reported result is the run of the reported request at the base's own tolerance (1e-8):
  // simulate() of that request gives the same COT.
  EXPECT_EQ(best["request"]["solver"]["rtol"], 1e-8);
  const RunSpec spec = api::parse_run_request(best["request"]);
  const json again = api::result_json(spec, simulate(spec));
  EXPECT_EQ(best["result"]["cot"], again["cot"]);

  // At least as good as the best point of a 4x4 grid over the box that meets the constraint,
  // both at the base tolerance (the grid through the sweep engine).
  sweep::SweepSpec grid;
  grid.base = kBase;
  grid.axes = {
      sweep::axis_from_json({{"path", "gait.alpha_deg"}, {"range", {{"from", 10}, {"to", 60}, {"count", 4}}}}, "a"),
      sweep::axis_from_json({{"path", "gait.omega_deg_s"}, {"range", {{"from", 30}, {"to", 210}, {"count", 4}}}}, "b")};
  double grid_best = std::numeric_limits<double>::infinity();
  sweep::SweepOptions so;
  so.jobs = 2;
  so.on_row = [&](const sweep::Row& row) {
    if (row.result && row.status == "completed" && row.result->mean_speed_m_s >= 0.15 && row.result->cot)
      grid_best = std::min(grid_best, *row.result->cot);
  };
  sweep::run_sweep(sweep::expand(grid), so);
  ASSERT_TRUE(std::isfinite(grid_best));
  EXPECT_LE(best["result"]["cot"].get<double>(), grid_best);

  // History: the best feasible COT so far never rises, and ends at the best evaluation's value.
  double last = std::numeric_limits<double>::infinity();
  for (const json& h : out["history"])
    if (!h.is_null()) {
      EXPECT_LE(h.get<double>(), last);
      last = h.get<double>();
    }
  EXPECT_EQ(last, best["evaluation"]["objectives"]["cot"].get<double>());
  EXPECT_EQ(out["optimizer"]["library"], "NLopt 2.7.1");
}

TEST(Optimization, SameProblemSameEvaluations) {
  json j = single_problem();
  j["max_evaluations"] = 40;
  const Problem p = parse_problem(j);
  OptimizationOptions o;
  o.jobs = 2;
  const json a = run_optimization(p, o), b = run_optimization(p, o);
  ASSERT_EQ(a["evaluations"].size(), b["evaluations"].size());
  for (std::size_t i = 0; i < a["evaluations"].size(); ++i)
    EXPECT_EQ(a["evaluations"][i]["request_hash"], b["evaluations"][i]["request_hash"]) << i;
}

TEST(Optimization, ParetoFrontIsNonDominatedAndSorted) {
  json j = single_problem();
  j.erase("objective");
  j["objectives"] = {"cot", "-mean_speed_m_s"};
  j["constraints"] = json::array();
  j["method"] = {{"population", 8}};
  j["max_evaluations"] = 48;
  const Problem p = parse_problem(j);
  OptimizationOptions o;
  o.jobs = 2;
  const json out = run_optimization(p, o);
  const json& front = out["pareto"];
  ASSERT_GE(front.size(), 3u) << out["summary"].dump();
  EXPECT_EQ(out["optimizer"]["algorithm"], "NSGA-II");
  EXPECT_LE(out["summary"]["evaluations"].get<std::size_t>(), 48u);
  // No evaluated point dominates a front point (minimise cot, maximise speed), checked here from
  // the output's own numbers; the front is sorted by COT and its speeds then rise.
  for (const json& f : front) {
    const double fc = f["objectives"]["cot"], fs = f["objectives"]["-mean_speed_m_s"];
    EXPECT_EQ(f["result"]["cot"].get<double>(), fc);
    for (const json& e : out["evaluations"]) {
      if (!e["feasible"].get<bool>()) continue;
      const double c = e["objectives"]["cot"], s = e["objectives"]["-mean_speed_m_s"];
      EXPECT_FALSE(c <= fc && s >= fs && (c < fc || s > fs)) << e.dump() << " dominates " << f["objectives"].dump();
    }
  }
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_LT(front[i - 1]["objectives"]["cot"].get<double>(), front[i]["objectives"]["cot"].get<double>());
    EXPECT_LT(front[i - 1]["objectives"]["-mean_speed_m_s"].get<double>(),
              front[i]["objectives"]["-mean_speed_m_s"].get<double>());
  }
}

TEST(Optimization, RangeObjectiveWithAMission) {
  json j = single_problem();
  j["base"]["mission"] = {{"battery_wh", 10}, {"hotel_w", 2}, {"propulsion_efficiency", 0.5}};
  j["objective"] = "-endurance.range_m";
  j["constraints"] = json::array();
  j["max_evaluations"] = 30;
  const Problem p = parse_problem(j);
  OptimizationOptions o;
  o.jobs = 1;
  const json out = run_optimization(p, o);
  ASSERT_TRUE(out["best"].is_object());
  const json& r = out["best"]["result"];
  EXPECT_EQ(out["best"]["objectives"]["-endurance.range_m"], r["endurance"]["range_m"]);
  // The longest range among the evaluations is the best one's (at the evaluation tolerance).
  double longest = 0;
  for (const json& e : out["evaluations"])
    if (e["feasible"].get<bool>()) longest = std::max(longest, e["objectives"]["-endurance.range_m"].get<double>());
  EXPECT_EQ(out["best"]["evaluation"]["objectives"]["-endurance.range_m"].get<double>(), longest);
}
