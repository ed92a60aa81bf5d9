// Codecs of the store: base64url, time-ordered ids, packed doubles, cursors, LIKE escaping.
#include <gtest/gtest.h>

#include <bit>
#include <set>

#include "db/internal/codec.hpp"
#include "db/internal/query_plan.hpp"

namespace eelab::db::detail {
namespace {

TEST(Base64Url, RoundTripsEveryLengthAndRejectsJunk) {
  std::string bytes;
  for (int n = 0; n < 70; ++n) {
    const auto enc = base64url_encode(bytes);
    EXPECT_EQ(enc.find_first_of("+/="), std::string::npos) << enc;
    const auto dec = base64url_decode(enc);
    ASSERT_TRUE(dec) << enc;
    EXPECT_EQ(*dec, bytes);
    bytes += static_cast<char>((n * 37 + 11) & 0xff);
  }
  EXPECT_EQ(base64url_encode("hello?"), "aGVsbG8_");
  for (const char* bad : {"a", "ab=c", "a+bc", "a/bc", "ab c", "aGVsbG9"})  // last: nonzero leftover bits
    EXPECT_FALSE(base64url_decode(bad)) << bad;
}

TEST(Ids, UniqueAndOrderedEvenWhenTheClockStepsBack) {
  IdGenerator gen;
  const auto t0 = std::chrono::system_clock::now();
  std::vector<std::string> ids;
  for (int i = 0; i < 5000; ++i) ids.push_back(gen.next(t0 + std::chrono::milliseconds(i % 3 == 0 ? -i : i / 10)));
  for (std::size_t i = 1; i < ids.size(); ++i) ASSERT_LT(ids[i - 1], ids[i]) << i;
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
  for (char c : ids[0]) EXPECT_NE(std::string("0123456789ABCDEFGHJKMNPQRSTVWXYZ").find(c), std::string::npos);
  // The first 10 characters are the millisecond: a later millisecond sorts later.
  IdGenerator other;
  const std::string first = other.next(t0);
  const std::string second = other.next(t0 + std::chrono::milliseconds(1));
  EXPECT_LT(first, second);
  EXPECT_LT(first.substr(0, 10), second.substr(0, 10));
}

TEST(PackedDoubles, LittleEndianAndBitExact) {
  const std::vector<double> v = {1.0, -0.0, std::bit_cast<double>(0x7FF0000000000001ull), 5e-324};
  const auto bytes = pack_doubles(v);
  ASSERT_EQ(bytes.size(), 32u);
  EXPECT_EQ(bytes[7], 0x3F);  // 1.0 = 0x3FF0000000000000, most significant byte last
  EXPECT_EQ(bytes[6], 0xF0);
  EXPECT_EQ(bytes[0], 0x00);
  const auto back = unpack_doubles(bytes.data(), bytes.size());
  ASSERT_EQ(back.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[i]), std::bit_cast<std::uint64_t>(v[i]));
}

TEST(Cursor, RoundTripsAndChecksTheSort) {
  const FieldInfo& cot = *find_field("cot");
  Cursor c;
  c.field = "cot";
  c.desc = true;
  c.value = 0.1 + 0.2;  // not a short decimal: must come back bit-identical
  c.id = "01HXYZ";
  const auto text = encode_cursor(c);
  const auto back = decode_cursor(text, cot, true);
  EXPECT_EQ(std::get<double>(back.value), 0.1 + 0.2);
  EXPECT_EQ(back.id, "01HXYZ");
  EXPECT_FALSE(back.null_phase);
  EXPECT_THROW(decode_cursor(text, cot, false), QueryError);
  EXPECT_THROW(decode_cursor(text, *find_field("energy_j"), true), QueryError);
  Cursor n = c;
  n.null_phase = true;
  n.value = std::monostate{};
  EXPECT_TRUE(decode_cursor(encode_cursor(n), cot, true).null_phase);
  // A null-phase cursor for a field that is never NULL is forged.
  n.field = "created_at";
  EXPECT_THROW(decode_cursor(encode_cursor(n), *find_field("created_at"), true), QueryError);
}

TEST(QueryPlan, OnlyWhitelistedTextReachesSql) {
  RunQuery q;
  q.robot = "snake";
  q.tag = "x' OR 1=1 --";
  q.text = "50%_";
  q.ranges = {{"cot", 0.0, 1.0}};
  const auto plan = plan_list(q);
  for (const auto& cond : plan.conditions) {
    EXPECT_EQ(cond.find("OR 1=1"), std::string::npos) << cond;
    EXPECT_EQ(cond.find("50"), std::string::npos) << cond;
  }
  std::size_t placeholders = 0;
  for (const auto& cond : plan.conditions)
    placeholders += static_cast<std::size_t>(std::count(cond.begin(), cond.end(), '?'));
  EXPECT_EQ(placeholders, plan.binds.size());
  EXPECT_EQ(like_substring("50%_\\"), "%50\\%\\_\\\\%");
}

TEST(QueryPlan, WhitelistsAreConsistent) {
  for (const auto& name : sortable_fields()) EXPECT_TRUE(find_field(name) && find_field(name)->sortable) << name;
  for (const auto& name : range_fields()) {
    const auto* f = find_field(name);
    ASSERT_TRUE(f) << name;
    EXPECT_NE(f->type, FieldType::text) << name;
  }
  EXPECT_NE(std::find(sortable_fields().begin(), sortable_fields().end(), "cot"), sortable_fields().end());
}

}  // namespace
}  // namespace eelab::db::detail
