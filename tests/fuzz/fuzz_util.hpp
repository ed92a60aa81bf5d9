#pragma once
// Shared by the libFuzzer targets: a finding is an abort with a message (libFuzzer then saves
// the input as crash-*). Expected refusals (a ProblemError, a 4xx) are not findings.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "api/json_text.hpp"
#include "api/problem.hpp"

namespace eelab::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

// An exception that escaped what the server calls. With FUZZ_IGNORE_KNOWN=1 (exploring past the
// known bugs of issue 11 until they are fixed; never in CI) invalid UTF-8 in dump()
// (type_error.316) and number overflow (out_of_range.406) are let through.
inline void unexpected(const std::exception& e, const std::string& where) {
  static const bool ignore_known =
      std::getenv("FUZZ_IGNORE_KNOWN") && std::string(std::getenv("FUZZ_IGNORE_KNOWN")) == "1";
  const std::string what = e.what();
  if (ignore_known &&
      (what.find("type_error.316") != std::string::npos || what.find("out_of_range.406") != std::string::npos))
    return;
  finding(where + ": an exception escaped: " + what);
}

// A refusal must be a client error (4xx) whose document can be written as the server and the
// CLI write it (api::dump_json_text: invalid UTF-8 echoed from the input becomes U+FFFD).
inline void check_problem(const api::Problem& p, const char* where) {
  if (p.status < 400 || p.status >= 500)
    finding(std::string(where) + ": a problem with status " + std::to_string(p.status));
  const std::string text = api::dump_json_text(p.to_json());
  if (!api::is_valid_utf8(text)) finding(std::string(where) + ": a problem document that is not UTF-8: " + text);
}

}  // namespace eelab::fuzz
