#pragma once
// Compact JSON text written straight into a string, byte for byte as nlohmann's dump() would
// write the same values (numbers by nlohmann's own serializer: shortest round-trip digits, "59.0",
// "1e-06", NaN and infinities as null; strings escaped as dump() escapes them, invalid UTF-8 as
// U+FFFD). For hot documents (the pages of GET /api/v1/runs) that would otherwise be built as a
// tree of std::map nodes only to be dumped. The writer does not sort keys: write them in the order
// dump() would (ascending byte order), or call it for documents whose order is yours.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace eelab::api {

class JsonWriter {
 public:
  explicit JsonWriter(std::string& out);

  void begin_object();
  void end_object();
  void begin_array();
  void end_array();
  void key(std::string_view k);  // the comma before it is written for you

  void value(std::string_view s);
  void value(const char* s) { value(std::string_view(s)); }
  void value(double d);
  void value(std::int64_t i);
  void value(bool b);
  void null();
  void value(const std::vector<std::string>& strings);
  template <class T>
  void value(const std::optional<T>& v) {
    if (v) value(*v);
    else null();
  }
  // Splices `json_text` as one value (it must be one complete JSON value).
  void raw(std::string_view json_text);

 private:
  void separate();  // a comma before a value that follows another in the same array/object
  std::string& out_;
  nlohmann::detail::serializer<nlohmann::json> numbers_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

}  // namespace eelab::api
