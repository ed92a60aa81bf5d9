// api/json_writer.hpp: text written straight, byte-identical to nlohmann's dump() of the same
// values (the reference is nlohmann itself: dump() of the tree built from the same values).
#include "api/json_writer.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "api/json_text.hpp"

using namespace eelab::api;
using nlohmann::json;

namespace {
// Doubles that exercise every branch of nlohmann's number format: integers ("59.0"), small and
// large exponents ("1e-06", "1e+300"), negative zero, subnormals, NaN and the infinities (null).
std::vector<double> awkward_doubles() {
  return {0.0,
          -0.0,
          59.0,
          1e-6,
          1e-5,
          0.1,
          1.0 / 3,
          123456789012345.0,
          1e15,
          1e16,
          1e17,
          1e300,
          -2.5e-308,
          std::numeric_limits<double>::denorm_min(),
          std::numeric_limits<double>::max(),
          std::numeric_limits<double>::quiet_NaN(),
          std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
}
std::vector<std::string> awkward_strings() {
  return {"",
          "plain",
          "with \"quotes\" and \\ back",
          "tab\tnew\nline\r",
          std::string("nul\0byte", 8),
          "\x01\x1f\x7f",
          "é ü 雪 🐍",
          "bad \xff utf8 \xc3",
          "/slash/",
          "\xed\xa0\x80 surrogate"};
}
}  // namespace

TEST(JsonWriter, ScalarsAreWrittenAsDumpWritesThem) {
  for (double d : awkward_doubles()) {
    std::string out;
    JsonWriter(out).value(d);
    EXPECT_EQ(out, dump_json_text(json(d))) << d;
  }
  for (std::int64_t i : {std::int64_t{0}, std::int64_t{-1}, std::numeric_limits<std::int64_t>::min(),
                         std::numeric_limits<std::int64_t>::max()}) {
    std::string out;
    JsonWriter(out).value(i);
    EXPECT_EQ(out, dump_json_text(json(i)));
  }
  for (const auto& s : awkward_strings()) {
    std::string out;
    JsonWriter(out).value(s);
    EXPECT_EQ(out, dump_json_text(json(s))) << s;
  }
}

TEST(JsonWriter, NestedContainersGetTheirCommasAndRawTextIsSpliced) {
  std::string out;
  JsonWriter w(out);
  w.begin_object();
  w.key("a");
  w.begin_array();
  w.value(std::int64_t{1});
  w.begin_object();
  w.end_object();
  w.begin_array();
  w.end_array();
  w.raw(R"({"x":[true,null]})");
  w.null();
  w.end_array();
  w.key("b");
  w.value(true);
  w.key("c");
  w.value(std::optional<double>{});
  w.key("d");
  w.value(std::vector<std::string>{"p", "q"});
  w.end_object();
  const json expected = {{"a", {1, json::object(), json::array(), {{"x", {true, nullptr}}}, nullptr}},
                         {"b", true},
                         {"c", nullptr},
                         {"d", {"p", "q"}}};
  EXPECT_EQ(out, dump_json_text(expected));
}

TEST(JsonWriter, RandomDocumentsMatchDump) {
  // Random flat objects of random values (seeded: a failure repeats), keys written in the order
  // dump() sorts them.
  std::mt19937_64 rng(20261218);
  const auto doubles = awkward_doubles();
  const auto strings = awkward_strings();
  for (int doc = 0; doc < 500; ++doc) {
    json reference = json::object();
    const int n = static_cast<int>(rng() % 12);
    for (int k = 0; k < n; ++k) {
      std::string key = "k";
      key += std::to_string(rng() % 100);  // (not "k" + ...: GCC 12 warns -Wrestrict on it, wrongly)
      switch (rng() % 4) {
        case 0: reference[key] = doubles[rng() % doubles.size()]; break;
        case 1: reference[key] = std::bit_cast<double>(rng()); break;  // any bit pattern
        case 2: reference[key] = strings[rng() % strings.size()]; break;
        default: reference[key] = static_cast<std::int64_t>(rng()); break;
      }
    }
    std::string out;
    JsonWriter w(out);
    w.begin_object();
    for (const auto& [key, v] : reference.items()) {
      w.key(key);
      if (v.is_number_float()) w.value(v.get<double>());
      else if (v.is_number_integer()) w.value(v.get<std::int64_t>());
      else w.value(v.get<std::string>());
    }
    w.end_object();
    ASSERT_EQ(out, dump_json_text(reference)) << "document " << doc;
  }
}
