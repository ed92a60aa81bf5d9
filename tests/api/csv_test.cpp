// api::csv_field / csv_record: the quoting rules of RFC 4180 (sect. 2, rules 5-7), plus edge
// spaces quoted so that readers which trim unquoted fields keep them.
#include "api/csv.hpp"

#include <gtest/gtest.h>

namespace eelab::api {
namespace {

TEST(Csv, PlainFieldsAreWrittenAsTheyAre) {
  EXPECT_EQ(csv_field("lateral"), "lateral");
  EXPECT_EQ(csv_field("1.5e-08"), "1.5e-08");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a b"), "a b");  // an inner space needs no quotes
}

TEST(Csv, SeparatorsQuotesLineBreaksAndEdgeSpacesAreQuoted) {
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");  // rule 7: a quote is doubled
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_field(" lead"), "\" lead\"");
  EXPECT_EQ(csv_field("trail "), "\"trail \"");
}

TEST(Csv, ARecordJoinsItsFieldsAndEndsWithANewline) {
  EXPECT_EQ(csv_record({"1", "x,y", "", "[1,2]"}), "1,\"x,y\",,\"[1,2]\"\n");
  EXPECT_EQ(csv_record({}), "\n");
}

}  // namespace
}  // namespace eelab::api
