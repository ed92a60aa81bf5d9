// The Cartesian product (size, order, every combination once), the values reaching the run
// specs, and validation of every grid point before anything runs.
#include <gtest/gtest.h>

#include <set>

#include "api/presets.hpp"
#include "api/run_request_json.hpp"
#include "sweep/grid.hpp"

using eelab::api::ProblemError;
using namespace eelab::sweep;
using nlohmann::json;

namespace {
SweepSpec snake_sweep(std::vector<std::string> axes) {
  SweepSpec s;
  s.base = eelab::api::preset_snake();
  for (const auto& a : axes) s.axes.push_back(parse_axis(a));
  return s;
}
}  // namespace

TEST(GridSize, IsTheProductOfTheAxisSizes) {
  const auto s = snake_sweep({"links=5,10,20", "gait.alpha_deg=10:90:10", "gait.pattern=lateral,eel"});
  EXPECT_EQ(grid_size(s.axes), 3u * 9u * 2u);
  EXPECT_EQ(grid_size({}), 1u);  // no axes: the base alone
}

TEST(GridSize, TooLargeIsAnError) {
  const auto s = snake_sweep({"gait.alpha_deg=1:100:1", "gait.delta_deg=1:100:1", "gait.gamma_deg=1:100:1"});
  try {
    grid_size(s.axes);
    FAIL() << "a 1e6-point grid was accepted";
  } catch (const ProblemError& e) {
    EXPECT_NE(e.problem().errors.at(0).limit.find("at most 100000 points"), std::string::npos);
    EXPECT_EQ(e.problem().errors.at(0).value, json("100 x 100 x 100"));
  }
}

TEST(GridExpand, EveryCombinationOnceFirstAxisSlowest) {
  const auto s = snake_sweep({"links=5,10,20", "gait.alpha_deg=10:90:10", "gait.pattern=lateral,eel"});
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 54u);
  std::set<std::string> combos, hashes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    EXPECT_EQ(p.index, i);
    ASSERT_TRUE(p.spec) << i;
    ASSERT_EQ(p.columns.size(), 3u);
    combos.insert(p.columns[0].second.dump() + p.columns[1].second.dump() + p.columns[2].second.dump());
    hashes.insert(p.hash);
    // The values reached the run spec.
    EXPECT_EQ(p.spec->snake.params.links, p.columns[0].second.get<int>());
    EXPECT_EQ(p.spec->snake.gait.alpha_deg, p.columns[1].second.get<double>());
    EXPECT_EQ(p.spec->snake.gait.pattern == eelab::GaitPattern::eel, p.columns[2].second == "eel");
    EXPECT_EQ(p.hash, eelab::api::request_hash(*p.spec));
  }
  EXPECT_EQ(combos.size(), 54u);
  EXPECT_EQ(hashes.size(), 54u);
  // Nested loops in the order given: the last axis fastest.
  EXPECT_EQ(points[0].columns[2].second, "lateral");
  EXPECT_EQ(points[1].columns[2].second, "eel");
  EXPECT_EQ(points[2].columns[1].second, json(20));
  EXPECT_EQ(points[18].columns[0].second, json(10));
}

TEST(GridExpand, IndexedArrayAxisChangesOneElement) {
  SweepSpec s;
  s.base = eelab::api::preset_rov();
  s.base.erase("thrust");  // the array comes from the defaults
  s.axes.push_back(parse_axis("thrust.tau[0]=2000,3000"));
  const auto points = expand(s);
  ASSERT_EQ(points.size(), 2u);
  ASSERT_TRUE(points[1].spec);
  EXPECT_EQ(points[1].spec->rov.tau[0], 3000.0);
  EXPECT_EQ(points[1].spec->rov.tau[1], 0.0);
}

TEST(GridAxes, SameFieldTwiceIsAnError) {
  auto s = snake_sweep({"links=5,10", "snake.links=20"});
  EXPECT_THROW(check_axes(s.axes), ProblemError);
  EXPECT_THROW(expand(s), ProblemError);
}

TEST(GridValidate, BadValueFailsFastNamingTheField) {
  const auto points = expand(snake_sweep({"links=5,10", "gait.alpha_deg=30,200"}));
  ASSERT_EQ(points.size(), 4u);
  EXPECT_TRUE(points[0].spec);
  EXPECT_FALSE(points[1].spec);
  EXPECT_TRUE(points[1].problem);
  try {
    require_valid(points);
    FAIL() << "an invalid grid passed";
  } catch (const ProblemError& e) {
    const auto& p = e.problem();
    EXPECT_EQ(p.status, 422);
    ASSERT_EQ(p.errors.size(), 1u);  // the same error at two points is listed once
    EXPECT_EQ(p.errors[0].field, "gait.alpha_deg");
    EXPECT_EQ(p.errors[0].value, json(200));
    EXPECT_NE(p.errors[0].limit.find("2 points"), std::string::npos) << p.errors[0].limit;
    EXPECT_NE(p.errors[0].limit.find("first at links=5, gait.alpha_deg=200"), std::string::npos) << p.errors[0].limit;
    EXPECT_NE(p.detail.find("2 of 4 grid points are invalid"), std::string::npos) << p.detail;
  }
}

TEST(GridValidate, UnknownFieldIsNamed) {
  const auto points = expand(snake_sweep({"gait.alpha_dge=10,20"}));
  try {
    require_valid(points);
    FAIL();
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().errors.at(0).field, "gait.alpha_dge");
  }
}

TEST(GridValidate, OtherRobotsSectionIsNamed) {
  SweepSpec s;
  s.base = eelab::api::preset_rov();
  s.axes.push_back(parse_axis("gait.alpha_deg=10,20"));
  try {
    require_valid(expand(s));
    FAIL();
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().errors.at(0).field, "gait");
  }
}

TEST(GridValidate, UnsettableFieldBecomesAnInvalidPoint) {
  const auto points = expand(snake_sweep({"links[0]=1,2"}));  // links is a number, not an array
  ASSERT_EQ(points.size(), 2u);
  ASSERT_TRUE(points[0].problem);
  EXPECT_EQ(points[0].problem->errors.at(0).field, "links[0]");
  EXPECT_THROW(require_valid(points), ProblemError);
}

TEST(GridValidate, ValidGridPasses) { EXPECT_NO_THROW(require_valid(expand(snake_sweep({"links=5,10"})))); }

TEST(SweepFile, RoundTripAndErrors) {
  const json j = json::parse(R"({"base": {"robot": "snake", "gait": {"pattern": "eel"}},
                                 "axes": [{"path": "links", "values": [5, 10]},
                                          {"path": "gait.alpha_deg", "range": {"from": 10, "to": 30, "step": 10}}]})");
  const SweepSpec s = parse_sweep_spec(j);
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[1].values, (std::vector<json>{10, 20, 30}));
  const SweepSpec back = parse_sweep_spec(sweep_spec_json(s));
  EXPECT_EQ(back.base, s.base);
  EXPECT_EQ(back.axes[1].values, s.axes[1].values);
  EXPECT_EQ(expand(back).size(), 6u);

  auto field_of = [](const std::string& text) -> std::string {
    try {
      parse_sweep_spec_text(text);
    } catch (const ProblemError& e) {
      return e.problem().errors.empty() ? e.problem().type : e.problem().errors[0].field;
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of(R"({"base": {}, "axis": []})"), "axis");
  EXPECT_EQ(field_of(R"({"base": 5})"), "base");
  EXPECT_EQ(field_of(R"({"axes": {}})"), "axes");
  EXPECT_EQ(field_of(R"({"axes": [{"path": "links", "values": [5]}, {"path": "x", "values": "1:2"}]})"), "x");
  EXPECT_EQ(field_of("{not json"), "/problems/malformed-json");
}
