// Parsing and validation of the run request (api/run_request_json.hpp).
#include "api/run_request_json.hpp"

#include <gtest/gtest.h>

using nlohmann::json;
using namespace eelab;
using namespace eelab::api;

namespace {

// The problem document thrown for `request`; fails the test if the request is accepted.
Problem problem_for(const json& request) {
  try {
    parse_run_request(request);
  } catch (const ProblemError& e) {
    return e.problem();
  }
  ADD_FAILURE() << "request was accepted: " << request.dump();
  return {};
}

// The error entry for `field`, or nullptr.
const FieldError* error_for(const Problem& p, const std::string& field) {
  for (const auto& e : p.errors)
    if (e.field == field) return &e;
  return nullptr;
}

}  // namespace

TEST(RunRequest, EmptyRequestIsThePapersSnake) {
  const RunSpec s = parse_run_request(json::object());
  EXPECT_EQ(s.robot, RobotKind::snake);
  // Paper sect. 5.1
  EXPECT_EQ(s.snake.params.links, 10);
  EXPECT_DOUBLE_EQ(s.snake.params.link_length_m, 0.28);
  EXPECT_DOUBLE_EQ(s.snake.params.link_mass_kg, 0.6597);
  EXPECT_DOUBLE_EQ(s.snake.params.cn, 8.4);
  EXPECT_DOUBLE_EQ(s.snake.kp, 200);
  EXPECT_DOUBLE_EQ(s.snake.kd, 5);
  EXPECT_DOUBLE_EQ(s.stop.distance_m, 4);
  EXPECT_EQ(s.stop.metric, DistanceMetric::euclidean);
  EXPECT_EQ(s.solver.method, SolverMethod::radau);  // eelab's default (the paper used MATLAB ode23tb)
}

TEST(RunRequest, RovDefaultsAreThePapersSetUp) {
  const RunSpec s = parse_run_request(json{{"robot", "rov"}});
  EXPECT_EQ(s.robot, RobotKind::rov);
  EXPECT_DOUBLE_EQ(s.rov.params.mass_kg, 3184);
  EXPECT_DOUBLE_EQ(s.rov.params.weight_n, 3184 * 9.81);
  EXPECT_DOUBLE_EQ(s.rov.params.M(0, 0), 3502.4);  // printed M, sect. 5.2
  EXPECT_DOUBLE_EQ(s.rov.params.D(1, 1), 2525);
  EXPECT_DOUBLE_EQ(s.rov.tau[0], 2000);
  EXPECT_DOUBLE_EQ(s.rov.initial_velocity[2], -2);  // model-notes §2 reading
  EXPECT_EQ(s.stop.metric, DistanceMetric::rise);
  EXPECT_DOUBLE_EQ(s.stop.max_time_s, 600);
}

TEST(RunRequest, NormalizedRequestRoundTrips) {
  for (const json& req :
       {json{{"robot", "snake"}, {"gait", {{"pattern", "eel"}, {"alpha_deg", 33.3}}}},
        json{{"robot", "rov"}, {"thrust", {{"tau", {5000, 0, 0, 0, 0, 1}}}}},
        json{{"snake", {{"links", 4}}}, {"gait", {{"pattern", "custom"}, {"profile", {1, 0.5, 0.25}}}}}}) {
    const json norm = normalized_request(parse_run_request(req));
    EXPECT_EQ(normalized_request(parse_run_request(norm)), norm);
    // Values given are kept exactly (no degree/radian round trip).
    if (req.contains("gait") && req["gait"].contains("alpha_deg"))
      EXPECT_EQ(norm["gait"]["alpha_deg"], req["gait"]["alpha_deg"]);
  }
}

TEST(RunRequest, HashIsStableAndSensitive) {
  const auto a = request_hash(parse_run_request(json::object()));
  EXPECT_EQ(a.size(), 16u);
  EXPECT_EQ(a, request_hash(parse_run_request(json{{"robot", "snake"}})));  // same normalized request
  EXPECT_NE(a, request_hash(parse_run_request(json{{"gait", {{"alpha_deg", 31}}}})));
}

TEST(RunRequest, OutOfRangeValuesNameFieldValueAndLimit) {
  struct Case {
    json request;
    std::string field;
  };
  const std::vector<Case> cases = {
      {{{"snake", {{"links", 1}}}}, "snake.links"},
      {{{"snake", {{"links", 201}}}}, "snake.links"},
      {{{"snake", {{"links", 5.5}}}}, "snake.links"},
      {{{"snake", {{"link_mass_kg", 0}}}}, "snake.link_mass_kg"},
      {{{"snake", {{"kd", -1}}}}, "snake.kd"},
      {{{"snake", {{"current_m_s", {0, 11}}}}}, "snake.current_m_s[1]"},
      {{{"gait", {{"alpha_deg", 500}}}}, "gait.alpha_deg"},
      {{{"gait", {{"omega_deg_s", 0}}}}, "gait.omega_deg_s"},
      {{{"gait", {{"pattern", "zigzag"}}}}, "gait.pattern"},
      {{{"stop", {{"distance_m", 0}}}}, "stop.distance_m"},
      {{{"stop", {{"max_time_s", -5}}}}, "stop.max_time_s"},
      {{{"stop", {{"metric", "rise"}}}}, "stop.metric"},  // rise is for the ROV only
      {{{"solver", {{"rtol", 0}}}}, "solver.rtol"},
      {{{"solver", {{"rtol", 1}}}}, "solver.rtol"},
      {{{"solver", {{"method", "euler"}}}}, "solver.method"},
      {{{"output", {{"rate_hz", 5000}}}}, "output.rate_hz"},
      {{{"robot", "rov"}, {"thrust", {{"tau", {1, 2, 3}}}}}, "thrust.tau"},
      {{{"robot", "rov"}, {"initial", {{"pose", {0, 0, 0, 0, 400, 0}}}}}, "initial.pose[4]"},
      {{{"robot", "rov"}, {"rov", {{"mass_kg", -1}}}}, "rov.mass_kg"},
      {{{"robot", "submarine"}}, "robot"},
  };
  for (const auto& c : cases) {
    const Problem p = problem_for(c.request);
    EXPECT_EQ(p.status, 422) << c.request.dump();
    const FieldError* e = error_for(p, c.field);
    ASSERT_NE(e, nullptr) << "no error for " << c.field << " in " << p.to_json().dump();
    EXPECT_FALSE(e->limit.empty());
  }
  // The value given is echoed back.
  const Problem p = problem_for({{"gait", {{"alpha_deg", 500}}}});
  EXPECT_EQ(error_for(p, "gait.alpha_deg")->value, 500);
  EXPECT_EQ(error_for(p, "gait.alpha_deg")->limit, "-180 <= alpha_deg <= 180");
}

TEST(RunRequest, WrongTypesAreErrors) {
  for (const auto& [req, field] : std::vector<std::pair<json, std::string>>{
           {{{"snake", {{"links", "ten"}}}}, "snake.links"},
           {{{"gait", {{"alpha_deg", true}}}}, "gait.alpha_deg"},
           {{{"gait", {{"alpha_deg", nullptr}}}}, "gait.alpha_deg"},
           {{{"gait", 7}}, "gait"},
           {{{"robot", 1}}, "robot"},
       }) {
    const Problem p = problem_for(req);
    EXPECT_NE(error_for(p, field), nullptr) << p.to_json().dump();
  }
  EXPECT_EQ(problem_for(json::array()).status, 422);
}

TEST(RunRequest, UnknownFieldsAreErrorsNotIgnored) {
  const Problem p = problem_for({{"gait", {{"alpha", 30}}}, {"colour", "red"}});
  EXPECT_NE(error_for(p, "gait.alpha"), nullptr);
  EXPECT_NE(error_for(p, "colour"), nullptr);
  // The other robot's sections are errors too.
  EXPECT_NE(error_for(problem_for({{"thrust", {{"tau", {1, 0, 0, 0, 0, 0}}}}}), "thrust"), nullptr);
  EXPECT_NE(error_for(problem_for({{"robot", "rov"}, {"gait", json::object()}}), "gait"), nullptr);
}

TEST(RunRequest, EveryBadFieldIsListed) {
  const Problem p = problem_for(
      {{"snake", {{"links", 0}, {"kp", -1}}}, {"gait", {{"alpha_deg", 999}}}, {"stop", {{"distance_m", -4}}}});
  EXPECT_EQ(p.errors.size(), 4u) << p.to_json().dump();
  const json doc = p.to_json();
  EXPECT_EQ(doc["status"], 422);
  EXPECT_EQ(doc["errors"].size(), 4u);
  EXPECT_TRUE(doc.contains("type") && doc.contains("title") && doc.contains("detail"));
}

TEST(RunRequest, CustomProfileNeedsOneValuePerJoint) {
  EXPECT_NE(error_for(problem_for({{"gait", {{"pattern", "custom"}}}}), "gait.profile"), nullptr);
  EXPECT_NE(error_for(problem_for({{"snake", {{"links", 5}}}, {"gait", {{"pattern", "custom"}, {"profile", {1, 1}}}}}),
                      "gait.profile"),
            nullptr);
  EXPECT_NE(error_for(problem_for({{"gait", {{"pattern", "lateral"}, {"profile", {1}}}}}), "gait.profile"), nullptr);
  const RunSpec s =
      parse_run_request({{"snake", {{"links", 3}}}, {"gait", {{"pattern", "custom"}, {"profile", {0.5, 1}}}}});
  EXPECT_EQ(s.snake.gait.profile, (std::vector<double>{0.5, 1}));
}

TEST(RunRequest, InertiaMatrixMustBeSymmetricPositiveDefinite) {
  json M = json::array();
  for (int i = 0; i < 6; ++i) {
    json row = json::array();
    for (int j = 0; j < 6; ++j) row.push_back(i == j ? (i == 2 ? -1.0 : 100.0) : 0.0);
    M.push_back(row);
  }
  EXPECT_NE(error_for(problem_for({{"robot", "rov"}, {"rov", {{"M", M}}}}), "rov.M"), nullptr);
  M[2][2] = 100.0;
  M[0][1] = 5.0;  // not symmetric
  EXPECT_NE(error_for(problem_for({{"robot", "rov"}, {"rov", {{"M", M}}}}), "rov.M"), nullptr);
  M[1][0] = 5.0;
  EXPECT_NO_THROW(parse_run_request({{"robot", "rov"}, {"rov", {{"M", M}}}}));
  EXPECT_NE(error_for(problem_for({{"robot", "rov"}, {"rov", {{"D", {{1, 2}}}}}}), "rov.D"), nullptr);
}

TEST(RunRequest, MalformedJsonIs400) {
  try {
    parse_run_request_text("{\"robot\": ");
    FAIL();
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().status, 400);
    EXPECT_EQ(e.problem().type, "/problems/malformed-json");
  }
}

TEST(RunRequest, MissionSectionIsValidatedAndNormalized) {
  // Every bad mission field is named with its value and limit.
  const Problem p = problem_for({{"mission",
                                  {{"battery_wh", 0},
                                   {"hotel_w", -1},
                                   {"propulsion_efficiency", 1.5},
                                   {"regeneration", "yes"},
                                   {"voltage", 12}}}});
  EXPECT_EQ(p.status, 422);
  ASSERT_EQ(p.errors.size(), 5u) << p.to_json().dump();
  EXPECT_EQ(error_for(p, "mission.battery_wh")->value, 0);
  EXPECT_EQ(error_for(p, "mission.battery_wh")->limit, "0 < battery_wh <= 1e+09");
  EXPECT_EQ(error_for(p, "mission.hotel_w")->limit, "0 <= hotel_w <= 1e+09");
  EXPECT_EQ(error_for(p, "mission.propulsion_efficiency")->value, 1.5);
  EXPECT_EQ(error_for(p, "mission.propulsion_efficiency")->limit, "0 < propulsion_efficiency <= 1");
  EXPECT_EQ(error_for(p, "mission.regeneration")->limit, "must be true or false");
  EXPECT_EQ(error_for(p, "mission.voltage")->limit, "unknown field");
  EXPECT_NE(error_for(problem_for({{"mission", 3}}), "mission"), nullptr);
  EXPECT_NE(error_for(problem_for({{"mission", {{"propulsion_efficiency", 0}}}}), "mission.propulsion_efficiency"),
            nullptr);

  // Absent: no mission in the normalized request (hashes of existing runs are unchanged).
  EXPECT_FALSE(normalized_request(parse_run_request(json::object())).contains("mission"));
  // Present: every field written back, defaults filled in, and the hash differs.
  const RunSpec spec = parse_run_request({{"mission", {{"hotel_w", 12}}}});
  const json n = normalized_request(spec);
  EXPECT_EQ(n["mission"],
            (json{{"battery_wh", 100.0}, {"hotel_w", 12.0}, {"propulsion_efficiency", 0.5}, {"regeneration", false}}));
  EXPECT_EQ(normalized_request(parse_run_request(n)), n);
  EXPECT_NE(request_hash(spec), request_hash(parse_run_request(json::object())));
}
