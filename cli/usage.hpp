#pragma once
// What the eelab subcommands share on their command lines: problem documents on stderr (exit 2)
// and the parsing of numeric option values.
#include <optional>
#include <string>

#include "api/problem.hpp"

namespace eelab::cli {

// Writes the problem document to stderr; returns the exit code for bad input, 2.
int print_problem(const api::Problem& problem);
// A 400 "Invalid command line" problem whose detail points at `eelab <command> --help` (at
// `eelab --help` when `command` is empty).
api::Problem usage_problem(const std::string& detail, const std::string& command);
// The whole text as an integer in lo..hi, or nothing.
std::optional<long> parse_integer(const std::string& text, long lo, long hi);
// The whole text as a number > 0, or nothing.
std::optional<double> parse_positive(const std::string& text);

}  // namespace eelab::cli
