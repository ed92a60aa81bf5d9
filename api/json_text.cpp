#include "api/json_text.hpp"

#include "api/problem.hpp"

namespace eelab::api {

namespace {
struct TooDeep {};
}  // namespace

JsonText parse_json_text(std::string_view text, int max_depth) {
  JsonText out;
  // The callback sees every object/array start with its depth (0 for the top level) before
  // anything below it is built; throwing there abandons the parse with the small prefix.
  const auto guard = [max_depth](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= max_depth)
      throw TooDeep{};
    return true;
  };
  try {
    out.value = nlohmann::json::parse(text.begin(), text.end(), guard);
  } catch (const TooDeep&) {
    out.value = nullptr;
    out.error = "JSON nesting is deeper than the limit of " + std::to_string(max_depth) + " levels";
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    out.value = nullptr;
    out.error = to_valid_utf8(e.what());
  }
  return out;
}

nlohmann::json parse_json_or_problem(std::string_view text, int max_depth) {
  JsonText t = parse_json_text(text, max_depth);
  if (!t.ok()) throw ProblemError(malformed_json(t.error));
  return std::move(t.value);
}

std::string dump_json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

namespace {
// The length of the well-formed UTF-8 sequence at s[i] (1 to 4), or 0 if there is none.
std::size_t sequence_length(std::string_view s, std::size_t i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return 1;
  std::size_t len;
  unsigned cp;
  if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F;
  else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F;
  else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07;
  else return 0;
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    const unsigned char cc = static_cast<unsigned char>(s[i + k]);
    if ((cc & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (cc & 0x3F);
  }
  const unsigned min = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return len;
}
}  // namespace

bool is_valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = sequence_length(s, i);
    if (len == 0) return false;
    i += len;
  }
  return true;
}

std::string to_valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = sequence_length(s, i);
    if (len == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    } else {
      out.append(s.substr(i, len));
      i += len;
    }
  }
  return out;
}

}  // namespace eelab::api
