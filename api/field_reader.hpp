#pragma once
// Reads one JSON object field by field, checking type, finiteness and range, and collecting
// every error (not only the first). Keys that were never asked for are reported as unknown.

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api/problem.hpp"

namespace eelab::api {

struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string text(const std::string& name) const;  // e.g. "0 < rtol < 1"
};

class FieldReader {
 public:
  // `object` may be null: the section is absent and every field takes its default.
  FieldReader(const nlohmann::json* object, std::string path, std::vector<FieldError>& errors);

  bool has(const char* key) const;
  double number(const char* key, double fallback, const Range& range);
  int integer(const char* key, int fallback, int lo, int hi);
  bool boolean(const char* key, bool fallback);
  std::string choice(const char* key, const std::string& fallback, const std::vector<std::string>& options);
  // A fixed-length array of numbers, every element within `range`.
  std::vector<double> numbers(const char* key, const std::vector<double>& fallback, std::size_t size,
                              const Range& range);
  // A size×size matrix of finite numbers.
  std::optional<std::vector<std::vector<double>>> matrix(const char* key, std::size_t size);
  // The raw value (null when absent), marked as known.
  const nlohmann::json* raw(const char* key) { return get(key); }
  // A sub-object (null when absent); reports a type error if it is not an object.
  const nlohmann::json* object(const char* key);
  void fail(const std::string& key, const nlohmann::json& value, const std::string& limit);
  // Report keys that no accessor asked for.
  void finish();

  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const nlohmann::json* get(const char* key);
  const nlohmann::json* obj_;
  std::string path_;
  std::vector<FieldError>& errors_;
  std::set<std::string> known_;
};

}  // namespace eelab::api
