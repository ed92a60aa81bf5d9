// RFC 9457 problem documents (api/problem.hpp).
#include "api/problem.hpp"

#include <gtest/gtest.h>

using namespace eelab::api;

TEST(Problem, InvalidFieldsDocument) {
  const Problem p =
      invalid_fields({{"gait.alpha_deg", 500, "-180 <= alpha_deg <= 180"}, {"snake.links", 1, "2 <= links <= 200"}});
  const auto j = p.to_json();
  EXPECT_EQ(j["status"], 422);
  EXPECT_EQ(j["type"], "/problems/invalid-fields");
  ASSERT_EQ(j["errors"].size(), 2u);
  EXPECT_EQ(j["errors"][0]["field"], "gait.alpha_deg");
  EXPECT_EQ(j["errors"][0]["value"], 500);
  EXPECT_EQ(j["errors"][0]["limit"], "-180 <= alpha_deg <= 180");
  EXPECT_NE(j["detail"].get<std::string>().find("snake.links"), std::string::npos);
}
