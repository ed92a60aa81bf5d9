// libFuzzer target: the run request (api/run_request_json.*). Any text either parses into a
// RunSpec, whose normalized request round-trips to the same spec and hash, or is refused with
// a 4xx ProblemError whose document can be written. Anything else (another exception, a
// sanitizer report, a 5xx problem) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/run_request_json.hpp"
#include "fuzz_util.hpp"

using namespace eelab;

namespace {
void one(const std::string& text);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    one(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    fuzz::unexpected(e, "run request");
  }
  return 0;
}

namespace {
void one(const std::string& text) {
  RunSpec spec;
  try {
    spec = api::parse_run_request_text(text);
  } catch (const api::ProblemError& e) {
    fuzz::check_problem(e.problem(), "parse_run_request_text");
    return;
  }
  // Accepted: the normalized form is complete, writable and parses to the same request.
  const nlohmann::json normal = api::normalized_request(spec);
  const std::string dumped = normal.dump();
  RunSpec again;
  try {
    again = api::parse_run_request(normal);
  } catch (const api::ProblemError& e) {
    fuzz::finding("the normalized request of an accepted request is refused: " + e.problem().to_json().dump() +
                  " request " + dumped);
  }
  if (api::request_hash(again) != api::request_hash(spec))
    fuzz::finding("the normalized request hashes differently: " + dumped);
}
}  // namespace
