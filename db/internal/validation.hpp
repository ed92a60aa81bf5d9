#pragma once
// The checks every backend makes of a write before it reaches its database (in the caller's
// thread), and the tags column's JSON. Throws ValidationError naming the field and the limit.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "db/records.hpp"

namespace eelab::db::detail {

bool valid_utf8(std::string_view s);
// Not empty (unless allowed), at most `max` bytes, valid UTF-8.
void check_text(const std::string& field, const std::string& value, std::size_t max, bool allow_empty);
// At most 32 tags of 1..64 bytes without control characters; duplicates dropped (first kept).
std::vector<std::string> checked_tags(const std::vector<std::string>& tags);
nlohmann::json parse_document(const std::string& field, const std::string& text);
// At most 1000 columns of 1..64 bytes; values a whole number of rows.
void check_samples(const SampleTable& t);
// The tags column (a JSON array of strings) back to a list; anything else reads as no tags.
std::vector<std::string> parse_tags(const std::string& text);

}  // namespace eelab::db::detail
