// The optimization problem file (optimize/problem.hpp): every bad field is a 422 naming the
// field, the value and the limit.
#include "optimize/problem.hpp"

#include <gtest/gtest.h>

#include <random>

using nlohmann::json;
using namespace eelab;
using namespace eelab::optimize;

namespace {

json good() {
  return json::parse(R"({"base": {"snake": {"links": 10}, "gait": {"pattern": "lateral"}},
    "vary": [{"path": "gait.alpha_deg", "min": 10, "max": 60}, {"path": "gait.omega_deg_s", "min": 30, "max": 210},
             {"path": "gait.delta_deg", "min": 10, "max": 90}],
    "objective": "cot", "constraints": [{"field": "mean_speed_m_s", "min": 0.3}],
    "max_evaluations": 300, "seed": 1})");
}

api::Problem problem_for(const json& j) {
  try {
    parse_problem(j);
  } catch (const api::ProblemError& e) {
    return e.problem();
  }
  ADD_FAILURE() << "problem was accepted: " << j.dump();
  return {};
}

const api::FieldError* error_for(const api::Problem& p, const std::string& field) {
  for (const auto& e : p.errors)
    if (e.field == field) return &e;
  return nullptr;
}

}  // namespace

TEST(OptimizeProblem, TheIssuesProblemParses) {
  const Problem p = parse_problem(good());
  ASSERT_EQ(p.vary.size(), 3u);
  EXPECT_EQ(p.vary[1].path, "gait.omega_deg_s");
  EXPECT_FALSE(p.vary[1].integer);
  EXPECT_EQ(p.objectives.size(), 1u);
  EXPECT_EQ(p.objectives[0].text(), "cot");
  ASSERT_EQ(p.constraints.size(), 1u);
  EXPECT_EQ(*p.constraints[0].min, 0.3);
  EXPECT_EQ(p.max_evaluations, 300u);
  // The problem written back reads back the same.
  EXPECT_EQ(problem_json(parse_problem(problem_json(p))), problem_json(p));
}

TEST(OptimizeProblem, IntegerFieldsAndMaximisedObjectives) {
  json j = good();
  j["vary"] = json::array(
      {{{"path", "links"}, {"min", 5}, {"max", 20}}, {{"path", "gait.alpha_deg"}, {"min", 10}, {"max", 60}}});
  j.erase("objective");
  j["objectives"] = {"cot", "-mean_speed_m_s"};
  const Problem p = parse_problem(j);
  EXPECT_TRUE(p.vary[0].integer);
  EXPECT_FALSE(p.vary[1].integer);
  EXPECT_TRUE(p.objectives[1].maximize);
  EXPECT_EQ(p.objectives[1].field, "mean_speed_m_s");
  // Integer bounds must be integers.
  j["vary"][0]["min"] = 5.5;
  EXPECT_NE(error_for(problem_for(j), "vary[0].min"), nullptr);
}

TEST(OptimizeProblem, EachBadFieldIsNamedWithValueAndLimit) {
  struct Case {
    std::function<void(json&)> change;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["vary"][0]["path"] = "gait.alpha"; }, "vary[0].path"},      // unknown field
      {[](json& j) { j["vary"][0]["path"] = "thrust.tau[0]"; }, "vary[0].path"},   // not a snake field
      {[](json& j) { j["vary"][0]["path"] = "gait.pattern"; }, "vary[0].path"},    // not numeric
      {[](json& j) { j["vary"][0]["path"] = "gait..x"; }, "vary[0].path"},         // malformed
      {[](json& j) { j["vary"][1]["path"] = "gait.alpha_deg"; }, "vary[1].path"},  // twice
      {[](json& j) { j["vary"][0]["min"] = 60; }, "vary[0].min"},                  // min >= max
      {[](json& j) { j["vary"][0]["max"] = 400; }, "vary[0].max"},                 // past |alpha| <= 180
      {[](json& j) { j["vary"][1]["min"] = 0; }, "vary[1].min"},                   // omega > 0
      {[](json& j) { j["vary"][0]["min"] = "ten"; }, "vary[0].min"},
      {[](json& j) { j["vary"][0]["step"] = 1; }, "vary[0].step"},
      {[](json& j) { j["vary"] = json::array(); }, "vary"},
      {[](json& j) { j.erase("vary"); }, "vary"},
      {[](json& j) { j["objective"] = "speed"; }, "objective"},
      {[](json& j) { j["objective"] = "-endurance.range_m"; }, "objective"},  // no mission in base
      {[](json& j) { j["objectives"] = {"cot"}; }, "objectives"},             // both given
      {[](json& j) { j["constraints"][0]["field"] = "pace"; }, "constraints[0].field"},
      {[](json& j) { j["constraints"][0]["max"] = 0.1; }, "constraints[0].min"},  // min >= max
      {[](json& j) { j["constraints"][0].erase("min"); }, "constraints[0]"},      // no bound
      {[](json& j) { j["max_evaluations"] = 10001; }, "max_evaluations"},         // too many
      {[](json& j) { j["max_evaluations"] = 5; }, "max_evaluations"},
      {[](json& j) { j["seed"] = -1; }, "seed"},
      {[](json& j) { j["evaluation_rtol"] = 0; }, "evaluation_rtol"},
      {[](json& j) {
         j["method"] = {{"global", "simplex"}};
       },
       "method.global"},
      {[](json& j) {
         j["method"] = {{"population", 10}};
       },
       "method.population"},
      {[](json& j) { j["base"]["gait"]["alpha_deg"] = 999; }, "base.gait.alpha_deg"},
      {[](json& j) { j["colour"] = "red"; }, "colour"},
  };
  for (const auto& c : cases) {
    json j = good();
    c.change(j);
    const api::Problem p = problem_for(j);
    EXPECT_EQ(p.status, 422) << j.dump();
    EXPECT_EQ(p.type, "/problems/invalid-optimization");
    const auto* e = error_for(p, c.field);
    ASSERT_NE(e, nullptr) << "no error for " << c.field << " in " << p.to_json().dump();
    EXPECT_FALSE(e->limit.empty());
  }
  // The limit of a bound outside the field's range is the field's own limit, and the value is echoed.
  json j = good();
  j["vary"][0]["max"] = 400;
  const api::Problem bound = problem_for(j);
  const auto* e = error_for(bound, "vary[0].max");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->value, 400);
  EXPECT_EQ(e->limit, "outside the field's limits: -180 <= alpha_deg <= 180");
  j = good();
  j["max_evaluations"] = 20000;
  const api::Problem budget = problem_for(j);
  ASSERT_NE(error_for(budget, "max_evaluations"), nullptr);
  EXPECT_EQ(error_for(budget, "max_evaluations")->limit, "10 <= max_evaluations <= 10000, an integer");
}

TEST(OptimizeProblem, EveryErrorIsListed) {
  json j = good();
  j["vary"][0]["min"] = 70;
  j["vary"][2]["path"] = "gait.nope";
  j["objective"] = "speed";
  j["max_evaluations"] = 0;
  const api::Problem p = problem_for(j);
  EXPECT_EQ(p.errors.size(), 4u) << p.to_json().dump();
}

TEST(OptimizeProblem, EnduranceNeedsAMissionAndThenWorks) {
  json j = good();
  j["objective"] = "-endurance.range_m";
  j["base"]["mission"] = {{"battery_wh", 100}, {"hotel_w", 5}};
  const Problem p = parse_problem(j);
  EXPECT_TRUE(p.objectives[0].maximize);
  EXPECT_EQ(p.objectives[0].field, "endurance.range_m");
  // mission fields can be varied too.
  j["vary"].push_back({{"path", "mission.hotel_w"}, {"min", 0}, {"max", 20}});
  EXPECT_EQ(parse_problem(j).vary.size(), 4u);
}

// Property test: random damage to a valid problem is a 422 (never a crash, never accepted
// silently when the damage is an error). Bounded: 300 mutations, seeded.
TEST(OptimizeProblem, RandomBadProblemsAre422) {
  std::mt19937 rng(16);
  const std::vector<json> junk = {nullptr, "x", -1, 0, 1e300, json::array(), json::object(), true, 3.5, "-cot"};
  const std::vector<std::string> top = {"base", "vary",   "objective",      "constraints", "max_evaluations",
                                        "seed", "method", "evaluation_rtol"};
  for (int i = 0; i < 300; ++i) {
    json j = good();
    const int kind = static_cast<int>(rng() % 3);
    const json& value = junk[rng() % junk.size()];
    if (kind == 0) j[top[rng() % top.size()]] = value;
    else if (kind == 1) j["vary"][rng() % 3][std::vector<std::string>{"path", "min", "max"}[rng() % 3]] = value;
    else j["constraints"][0][std::vector<std::string>{"field", "min", "max"}[rng() % 3]] = value;
    try {
      parse_problem(j);
    } catch (const api::ProblemError& e) {
      EXPECT_EQ(e.problem().status, 422) << j.dump();
      EXPECT_FALSE(e.problem().errors.empty()) << j.dump();
      for (const auto& fe : e.problem().errors) EXPECT_FALSE(fe.limit.empty());
    }
  }
}
