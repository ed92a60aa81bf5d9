#include "cli/options.hpp"

#include "api/problem.hpp"
#include "cli/usage.hpp"

namespace eelab::cli {

OptionReader::OptionReader(const std::vector<std::string>& args, std::string command)
    : args_(args), command_(std::move(command)), i_(0) {}

bool OptionReader::next() {
  if (started_) ++i_;
  started_ = true;
  return i_ < args_.size();
}

bool OptionReader::is(std::initializer_list<std::string_view> names) const {
  for (std::string_view n : names)
    if (arg() == n) return true;
  return false;
}

const std::string& OptionReader::value() {
  if (i_ + 1 >= args_.size()) fail(arg() + " needs a value");
  return args_[++i_];
}

std::pair<std::string, std::string> OptionReader::path_value() {
  const std::string& v = value();
  const auto eq = v.find('=');
  if (eq == std::string::npos || eq == 0) fail("--set needs PATH=VALUE, got \"" + v + "\"");
  return {v.substr(0, eq), v.substr(eq + 1)};
}

long OptionReader::integer(long lo, long hi) {
  const std::string& option = arg();
  const std::string& v = value();
  const auto n = parse_integer(v, lo, hi);
  if (!n) fail(option + " needs an integer " + std::to_string(lo) + ".." + std::to_string(hi) + ", got \"" + v + "\"");
  return *n;
}

double OptionReader::positive(std::string_view unit) {
  const std::string& option = arg();
  const std::string& v = value();
  const auto x = parse_positive(v);
  if (!x) fail(option + " needs a positive number" + std::string(unit) + ", got \"" + v + "\"");
  return *x;
}

void OptionReader::fail(const std::string& detail) const { throw api::ProblemError(usage_problem(detail, command_)); }

}  // namespace eelab::cli
