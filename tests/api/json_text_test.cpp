// JSON text at the boundary (api/json_text.hpp): depth limit, numbers out of range, invalid
// UTF-8 on output, the UTF-8 check. Expected values are from RFC 8259 / RFC 3629 and the
// nlohmann documentation (dump's error_handler_t::replace writes U+FFFD).
#include "api/json_text.hpp"

#include <gtest/gtest.h>

#include "api/problem.hpp"

using namespace eelab::api;

namespace {
std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
}
}  // namespace

TEST(JsonText, DepthUpToTheLimitParsesBeyondItIsAnError) {
  EXPECT_TRUE(parse_json_text(nested(kMaxJsonDepth)).ok());
  const JsonText deep = parse_json_text(nested(kMaxJsonDepth + 1));
  EXPECT_FALSE(deep.ok());
  EXPECT_NE(deep.error.find("deeper than the limit of 64"), std::string::npos) << deep.error;
  // 200 000 levels (issue 11): refused at level 65, nothing deeper is built.
  EXPECT_FALSE(parse_json_text(nested(200000)).ok());
  // Objects count as levels too.
  std::string objects;
  for (int i = 0; i < 70; ++i) objects += "{\"a\":";
  objects += "1" + std::string(70, '}');
  EXPECT_FALSE(parse_json_text(objects).ok());
}

TEST(JsonText, OutOfRangeNumbersAndSyntaxErrorsAreErrorsNotExceptions) {
  EXPECT_FALSE(parse_json_text("1e400").ok());
  EXPECT_FALSE(parse_json_text("{\"kp\": -1e400}").ok());
  EXPECT_FALSE(parse_json_text("{").ok());
  EXPECT_FALSE(parse_json_text("").ok());
  EXPECT_FALSE(parse_json_text("\"\xC3\x28\"").ok());  // invalid UTF-8 in a string
  EXPECT_DOUBLE_EQ(parse_json_text("1e300").value.get<double>(), 1e300);
  EXPECT_THROW(parse_json_or_problem("[1,"), ProblemError);
  try {
    parse_json_or_problem(nested(100));
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.problem().status, 400);
  }
}

TEST(JsonText, DumpWritesInvalidUtf8AsReplacementCharacter) {
  const nlohmann::json j = {{"id", std::string("a\xFF"
                                               "b")}};
  EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);  // what the default does
  EXPECT_EQ(dump_json_text(j),
            "{\"id\":\"a\xEF\xBF\xBD"
            "b\"}");
}

TEST(JsonText, Utf8Check) {
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("plain ascii"));
  EXPECT_TRUE(is_valid_utf8("\xC3\xA9"));          // é
  EXPECT_TRUE(is_valid_utf8("\xE2\x82\xAC"));      // €
  EXPECT_TRUE(is_valid_utf8("\xF0\x9F\x90\x8D"));  // 🐍, 4 bytes
  EXPECT_TRUE(is_valid_utf8("\xF4\x8F\xBF\xBF"));  // U+10FFFF
  EXPECT_FALSE(is_valid_utf8("\xFF"));
  EXPECT_FALSE(is_valid_utf8("\xC3\x28"));          // bad continuation
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xE0\x80\xAF"));      // overlong, 3 bytes
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));      // surrogate U+D800
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(is_valid_utf8("\xE2\x82"));          // truncated
}

TEST(JsonText, InvalidBytesBecomeReplacementCharactersAndParseErrorsAreUtf8) {
  EXPECT_EQ(to_valid_utf8("a\xFF"
                          "b"),
            "a\xEF\xBF\xBD"
            "b");
  EXPECT_EQ(to_valid_utf8("\xC3\xA9"), "\xC3\xA9");
  EXPECT_EQ(to_valid_utf8("\xE2\x82"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // truncated: each byte replaced
  // nlohmann quotes the offending input in its message; the error must still be UTF-8, so any
  // writer can write the problem document that carries it.
  const JsonText t = parse_json_text("{\"tags\": [\"\xC3\x28\"]}");
  ASSERT_FALSE(t.ok());
  EXPECT_TRUE(is_valid_utf8(t.error)) << t.error;
}
