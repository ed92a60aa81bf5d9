// Axis parsing: lists, ranges, and every malformed range giving a problem document that names
// the axis. Expected values are the decimal numbers the ranges denote (exact where the doubles
// are exact, else within 1e-15 relative).
#include <gtest/gtest.h>

#include "sweep/axis.hpp"

using eelab::api::ProblemError;
using eelab::sweep::Axis;
using eelab::sweep::axis_from_json;
using eelab::sweep::parse_axis;
using nlohmann::json;

namespace {

// The problem's first error for an axis text that must be rejected.
eelab::api::FieldError axis_error(const std::string& text) {
  try {
    parse_axis(text);
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().status, 422);
    EXPECT_EQ(e.problem().type, "/problems/invalid-sweep");
    EXPECT_FALSE(e.problem().errors.empty());
    if (!e.problem().errors.empty()) return e.problem().errors.front();
  }
  ADD_FAILURE() << "no error for \"" << text << "\"";
  return {};
}

std::vector<double> doubles(const Axis& a) {
  std::vector<double> v;
  for (const auto& j : a.values) v.push_back(j.get<double>());
  return v;
}

}  // namespace

TEST(AxisList, IntegersStayIntegers) {
  const Axis a = parse_axis("links=5,10,20");
  EXPECT_EQ(a.path, "links");
  ASSERT_EQ(a.values.size(), 3u);
  EXPECT_EQ(a.values[0], json(5));
  EXPECT_EQ(a.values[2], json(20));
  for (const auto& v : a.values) EXPECT_TRUE(v.is_number_integer());
}

TEST(AxisList, BareWordsAreStrings) {
  const Axis a = parse_axis("gait.pattern=lateral,eel");
  ASSERT_EQ(a.values.size(), 2u);
  EXPECT_EQ(a.values[0], json("lateral"));
  EXPECT_EQ(a.values[1], json("eel"));
}

TEST(AxisList, CommasInsideJsonDoNotSplit) {
  const Axis a = parse_axis(R"(thrust.tau=[1,0,0,0,0,0],[2,0,0,0,0,0])");
  ASSERT_EQ(a.values.size(), 2u);
  EXPECT_EQ(a.values[1], json::parse("[2,0,0,0,0,0]"));
  const Axis b = parse_axis(R"(x="a:b","c,d")");
  ASSERT_EQ(b.values.size(), 2u);
  EXPECT_EQ(b.values[0], json("a:b"));
  EXPECT_EQ(b.values[1], json("c,d"));
}

TEST(AxisList, SingleValue) {
  const Axis a = parse_axis("gait.alpha_deg=42.5");
  ASSERT_EQ(a.values.size(), 1u);
  EXPECT_EQ(a.values[0], json(42.5));
}

TEST(AxisRange, IntegerStepIncludesBothEnds) {
  const Axis a = parse_axis("gait.alpha_deg=10:90:10");
  ASSERT_EQ(a.values.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(a.values[i], json(10 + 10 * static_cast<int>(i)));
    EXPECT_TRUE(a.values[i].is_number_integer());
  }
  const Axis t = parse_axis("thrust.tau[0]=2000:8000:500");
  EXPECT_EQ(t.path, "thrust.tau[0]");
  ASSERT_EQ(t.values.size(), 13u);
  EXPECT_EQ(t.values.back(), json(8000));
}

TEST(AxisRange, DecimalStepGivesTheDecimalValues) {
  // 0.1 + 2 * 0.1 is 0.30000000000000004 in doubles; the axis gives the double nearest 0.3.
  const Axis a = parse_axis("x=0.1:0.5:0.1");
  EXPECT_EQ(doubles(a), (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5}));
  const Axis b = parse_axis("x=0:1:0.25");
  EXPECT_EQ(doubles(b), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
}

TEST(AxisRange, StepThatDoesNotReachTheEndStopsBeforeIt) {
  const Axis a = parse_axis("x=10:95:10");
  ASSERT_EQ(a.values.size(), 9u);
  EXPECT_EQ(a.values.back(), json(90));
}

TEST(AxisRange, DescendingWithNegativeStep) {
  const Axis a = parse_axis("x=90:10:-20");
  EXPECT_EQ(doubles(a), (std::vector<double>{90, 70, 50, 30, 10}));
}

TEST(AxisRange, EqualEndsGiveOneValue) {
  EXPECT_EQ(parse_axis("x=5:5:1").values, (std::vector<json>{5}));
  EXPECT_EQ(parse_axis("x=5:5#1").values, (std::vector<json>{5}));
}

TEST(AxisRange, CountIsEvenlySpacedWithEnds) {
  EXPECT_EQ(doubles(parse_axis("gait.alpha_deg=20:30#5")), (std::vector<double>{20, 22.5, 25, 27.5, 30}));
  const Axis w = parse_axis("gait.omega_deg_s=90:210#5");
  EXPECT_EQ(w.values, (std::vector<json>{90, 120, 150, 180, 210}));
  for (const auto& v : w.values) EXPECT_TRUE(v.is_number_integer());  // (210-90)/4 = 30: integers
  const auto thirds = doubles(parse_axis("x=0:1#4"));
  ASSERT_EQ(thirds.size(), 4u);
  EXPECT_EQ(thirds[0], 0.0);
  EXPECT_NEAR(thirds[1], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(thirds[2], 2.0 / 3.0, 1e-15);
  EXPECT_EQ(thirds[3], 1.0);
}

TEST(AxisRange, BadRangesAreClearErrors) {
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {"gait.alpha_deg=10:90:0", "step must not be 0"},
      {"gait.alpha_deg=10:90:-10", "sign of hi - lo"},
      {"gait.alpha_deg=90:10:10", "sign of hi - lo"},
      {"gait.alpha_deg=10:x:10", "\"x\" is not a finite number"},
      {"gait.alpha_deg=nan:1:1", "not a finite number"},
      {"gait.alpha_deg=1:inf:1", "not a finite number"},
      {"gait.alpha_deg=1:2:3:4", "too many ':'"},
      {"gait.alpha_deg=1:2", "step or count is missing"},
      {"gait.alpha_deg=1:2#0", "count must be at least 1"},
      {"gait.alpha_deg=1:2#1", "lo == hi"},
      {"gait.alpha_deg=1:2#2.5", "not an integer"},
      {"gait.alpha_deg=0:1e9:1", "at most 100000 values"},
      {"gait.alpha_deg=", "at least one value"},
      {"gait.alpha_deg=5,,6", "empty value"},
      {"gait.alpha_deg=5,", "empty value"},
      {"gait.alpha_deg=1,2:3:1", "looks like a range"},
  };
  for (const auto& c : cases) {
    const auto e = axis_error(c.text);
    EXPECT_EQ(e.field, "gait.alpha_deg") << c.text;
    EXPECT_NE(e.limit.find(c.says), std::string::npos) << c.text << " → " << e.limit;
  }
}

TEST(AxisSyntax, MissingEqualsOrBadPath) {
  EXPECT_NE(axis_error("links").limit.find("PATH=VALUES"), std::string::npos);
  EXPECT_NE(axis_error("=5").limit.find("PATH=VALUES"), std::string::npos);
  const auto e = axis_error("gait..alpha_deg=1,2");
  EXPECT_EQ(e.field, "gait..alpha_deg");
  EXPECT_NE(e.limit.find("malformed"), std::string::npos);
  EXPECT_NE(axis_error("thrust.tau[x]=1").limit.find("index"), std::string::npos);
}

TEST(AxisJson, ValuesRangeAndStringForms) {
  EXPECT_EQ(axis_from_json({{"path", "links"}, {"values", {5, 10}}}, "axes[0]").values, (std::vector<json>{5, 10}));
  EXPECT_EQ(axis_from_json({{"path", "links"}, {"values", "5:15:5"}}, "axes[0]").values,
            (std::vector<json>{5, 10, 15}));
  const Axis r = axis_from_json(
      json::parse(R"({"path": "gait.delta_deg", "range": {"from": 10, "to": 70, "count": 5}})"), "axes[0]");
  EXPECT_EQ(r.values, (std::vector<json>{10, 25, 40, 55, 70}));
  const Axis s = axis_from_json(json::parse(R"({"path": "x", "range": {"from": 0.5, "to": 1.5, "step": 0.5}})"), "a");
  EXPECT_EQ(doubles(s), (std::vector<double>{0.5, 1.0, 1.5}));
}

TEST(AxisJson, ErrorsNameTheAxisEntry) {
  auto field_of = [](const json& j) -> std::string {
    try {
      axis_from_json(j, "axes[2]");
    } catch (const ProblemError& e) {
      return e.problem().errors.at(0).field;
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "values": [1], "range": {"from": 1, "to": 2, "step": 1}})")),
            "axes[2]");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "vals": [1]})")), "axes[2].vals");
  EXPECT_EQ(field_of(json::parse(R"({"values": [1]})")), "axes[2].path");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "values": []})")), "axes[2].values");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "range": {"from": 1, "to": 2, "step": 1, "count": 2}})")),
            "axes[2].range");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "range": {"from": 1, "to": 2, "count": 2.5}})")),
            "axes[2].range.count");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "range": {"from": "1", "to": 2, "step": 1}})")),
            "axes[2].range.from");
  EXPECT_EQ(field_of(json::parse(R"({"path": "x", "range": {"from": 1, "to": 2, "step": 0}})")), "x");
}

// Issue 11: axis text from the command line that is not UTF-8 is refused at the axis (a 422
// problem naming it), before it can reach a request, a hash or a document.
TEST(Axis, TextThatIsNotUtf8IsRefused) {
  try {
    parse_axis("gait.pattern=lateral,e\xDEl");
    FAIL() << "accepted";
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().status, 422);
    ASSERT_EQ(e.problem().errors.size(), 1u);
    EXPECT_EQ(e.problem().errors[0].field, "axis");
    EXPECT_NE(e.problem().errors[0].limit.find("UTF-8"), std::string::npos);
  }
}
