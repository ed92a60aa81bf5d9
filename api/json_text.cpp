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
    out.error = e.what();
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

bool is_valid_utf8(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len;
    unsigned cp;
    if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F;
    else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F;
    else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07;
    else return false;
    if (i + static_cast<std::size_t>(len) > n) return false;
    for (int k = 1; k < len; ++k) {
      const unsigned char cc = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    const unsigned min = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<std::size_t>(len);
  }
  return true;
}

}  // namespace eelab::api
