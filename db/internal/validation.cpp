#include "db/internal/validation.hpp"

#include <unordered_set>

#include "db/errors.hpp"

namespace eelab::db::detail {

using nlohmann::json;

std::vector<std::string> parse_tags(const std::string& text) {
  std::vector<std::string> tags;
  if (text == "[]") return tags;  // most runs: no parse (a page of runs lists 50 of these)
  const json j = json::parse(text, nullptr, false);
  if (j.is_array())
    for (const auto& t : j)
      if (t.is_string()) tags.push_back(t.get<std::string>());
  return tags;
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
    i += n;
  }
  return true;
}

void check_text(const std::string& field, const std::string& value, std::size_t max, bool allow_empty) {
  if (!allow_empty && value.empty()) throw ValidationError(field, value, "not empty");
  if (value.size() > max)
    throw ValidationError(field, value.substr(0, 80), "at most " + std::to_string(max) + " bytes");
  if (!valid_utf8(value)) throw ValidationError(field, "", "valid UTF-8");
}

std::vector<std::string> checked_tags(const std::vector<std::string>& tags) {
  if (tags.size() > 32) throw ValidationError("tags", std::to_string(tags.size()) + " tags", "at most 32 tags");
  std::vector<std::string> out;
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const std::string field = "tags[" + std::to_string(i) + "]";
    check_text(field, tags[i], 64, false);
    for (char ch : tags[i])
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
        throw ValidationError(field, tags[i], "no control characters");
    if (seen.insert(tags[i]).second) out.push_back(tags[i]);  // duplicates are dropped
  }
  return out;
}

json parse_document(const std::string& field, const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw ValidationError(field, text.substr(0, 80), "a JSON document");
  return j;
}

void check_samples(const SampleTable& t) {
  if (t.columns.empty() && !t.values.empty())
    throw ValidationError("samples.columns", "[]", "at least one column when there are values");
  if (t.columns.size() > 1000)
    throw ValidationError("samples.columns", std::to_string(t.columns.size()), "<= 1000 columns");
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    check_text("samples.columns[" + std::to_string(i) + "]", t.columns[i], 64, false);
  if (!t.columns.empty() && t.values.size() % t.columns.size() != 0)
    throw ValidationError("samples.values", std::to_string(t.values.size()) + " values",
                          "a multiple of the " + std::to_string(t.columns.size()) + " columns");
}

}  // namespace eelab::db::detail
