// Dotted field paths (api/field_path.hpp), used by --set and sweep axes.
#include "api/field_path.hpp"

#include <gtest/gtest.h>

#include "api/run_request_json.hpp"

using nlohmann::json;
using namespace eelab::api;

TEST(FieldPath, Pointers) {
  EXPECT_EQ(field_pointer("gait.alpha_deg").to_string(), "/gait/alpha_deg");
  EXPECT_EQ(field_pointer("links").to_string(), "/snake/links");  // bare snake parameter
  EXPECT_EQ(field_pointer("thrust.tau[0]").to_string(), "/thrust/tau/0");
  EXPECT_EQ(field_pointer("rov.M[1][2]").to_string(), "/rov/M/1/2");
  EXPECT_EQ(field_pointer("robot").to_string(), "/robot");
  for (const char* bad : {"", ".", "gait.", ".gait", "tau[", "tau[]", "tau[x]", "tau[1]x", "a..b"})
    EXPECT_THROW(field_pointer(bad), std::invalid_argument) << bad;
}

// Issue 11 item 4: an index past the longest request array (199 joints) is refused before any
// array grows to reach it; '~' and '/' (JSON-pointer syntax) are no field names (found by the
// sweep fuzzer: "a~b" threw nlohmann's parse_error past the sweep parser).
TEST(FieldPath, IndicesAreBoundedAndNamesAreIdentifiers) {
  EXPECT_EQ(field_pointer("gait.phase_deg[255]").to_string(), "/gait/phase_deg/255");
  for (const char* bad : {"thrust.tau[256]", "thrust.tau[200000000]", "thrust.tau[99999999999999999999999]", "a~b",
                          "a~0b", "gait/x", "gait.alpha deg"})
    EXPECT_THROW(field_pointer(bad), std::invalid_argument) << bad;
  try {
    field_pointer("thrust.tau[200000000]");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit of 255"), std::string::npos) << e.what();
  }
}

TEST(FieldPath, IndexedSetKeepsTheOtherDefaults) {
  json req = {{"robot", "rov"}};
  set_field(req, "thrust.tau[0]", 3000, default_request_for(req));
  EXPECT_EQ(req["thrust"]["tau"], json({3000.0, 0.0, 0.0, 0.0, 0.0, 0.0}));
  const auto spec = parse_run_request(req);
  EXPECT_DOUBLE_EQ(spec.rov.tau[0], 3000);
}

TEST(FieldPath, ValuesParseAsJsonOrString) {
  EXPECT_EQ(parse_value("40"), 40);
  EXPECT_EQ(parse_value("[1,2]"), json({1, 2}));
  EXPECT_EQ(parse_value("eel"), "eel");
  EXPECT_EQ(parse_value("\"eel\""), "eel");
}
