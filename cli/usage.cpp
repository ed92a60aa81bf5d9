#include "cli/usage.hpp"

#include "api/json_text.hpp"

#include <iostream>
#include <stdexcept>

namespace eelab::cli {

int print_problem(const api::Problem& problem) {
  std::cerr << api::dump_json_text(problem.to_json(), 2) << "\n";
  return 2;
}

api::Problem usage_problem(const std::string& detail, const std::string& command) {
  api::Problem p;
  p.type = "/problems/usage";
  p.title = "Invalid command line";
  p.status = 400;
  p.detail = detail + " (see eelab " + (command.empty() ? "" : command + " ") + "--help)";
  return p;
}

std::optional<long> parse_integer(const std::string& text, long lo, long hi) {
  try {
    std::size_t used = 0;
    const long n = std::stol(text, &used);
    if (used != text.size() || n < lo || n > hi) return std::nullopt;
    return n;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<double> parse_positive(const std::string& text) {
  try {
    std::size_t used = 0;
    const double x = std::stod(text, &used);
    if (used != text.size() || !(x > 0)) return std::nullopt;
    return x;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace eelab::cli
