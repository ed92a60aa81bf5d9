#pragma once
// JSON text at the boundary: every document read from outside bytes (HTTP bodies, WebSocket
// messages, request and sweep files) is parsed here, and every document that may echo outside
// bytes is written here.
//   - parse_json_text refuses nesting deeper than kMaxJsonDepth (arrays and objects) before the
//     value is built, so no code meets attacker-chosen depth; numbers out of double range
//     (1e400) are errors, not exceptions of another type.
//   - dump_json_text writes invalid UTF-8 in strings as U+FFFD instead of throwing
//     (nlohmann's dump() throws type_error.316 by default).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace eelab::api {

inline constexpr int kMaxJsonDepth = 64;

struct JsonText {
  nlohmann::json value;
  std::string error;  // empty when the text parsed; valid UTF-8 (the parser quotes the input)
  bool ok() const { return error.empty(); }
};

// Parses `text`; on failure `error` says why (the parser's message, or the depth limit).
JsonText parse_json_text(std::string_view text, int max_depth = kMaxJsonDepth);
// Like parse_json_text, throwing api::ProblemError (400 malformed JSON) on failure.
nlohmann::json parse_json_or_problem(std::string_view text, int max_depth = kMaxJsonDepth);

// Serialises `j` (indent < 0: compact); invalid UTF-8 becomes U+FFFD, never an exception.
std::string dump_json_text(const nlohmann::json& j, int indent = -1);

// `s` with every byte that does not start a well-formed sequence replaced by U+FFFD.
std::string to_valid_utf8(std::string_view s);

// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points > U+10FFFF).
bool is_valid_utf8(std::string_view s);

}  // namespace eelab::api
