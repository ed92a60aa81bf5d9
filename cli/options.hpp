#pragma once
// The command-line walk that `eelab simulate`, `sweep` and `paper` share: one argument at a time,
// an option's value, --set PATH=VALUE, numeric values in a range. A bad argument throws
// api::ProblemError with the usage problem of the command (cli/usage.hpp), so each command
// catches once and prints it (exit 2). The detail texts are the commands' documented ones.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace eelab::cli {

class OptionReader {
 public:
  // `command` names the subcommand in problems ("see eelab <command> --help").
  OptionReader(const std::vector<std::string>& args, std::string command);

  // Moves to the next argument; false when none is left.
  bool next();
  const std::string& arg() const { return args_[i_]; }
  // The current argument is one of `names`.
  bool is(std::initializer_list<std::string_view> names) const;
  bool is_help() const { return is({"--help", "-h"}); }
  // Looks like an option ("-x", "--xyz"): not a file name, "-" or PATH=VALUES.
  bool is_option() const { return arg().size() > 1 && arg()[0] == '-'; }

  // The value after the current option (consumed); throws "<option> needs a value".
  const std::string& value();
  // --set's PATH=VALUE, split at the first '='; throws "--set needs PATH=VALUE, got ...".
  std::pair<std::string, std::string> path_value();
  // The value as an integer in lo..hi; throws "<option> needs an integer lo..hi, got ...".
  long integer(long lo, long hi);
  // The value as a number > 0; throws "<option> needs a positive number<unit>, got ...".
  double positive(std::string_view unit = "");

  // Throws the usage problem with `detail`.
  [[noreturn]] void fail(const std::string& detail) const;

 private:
  const std::vector<std::string>& args_;
  std::string command_;
  std::size_t i_;
  bool started_ = false;
};

}  // namespace eelab::cli
