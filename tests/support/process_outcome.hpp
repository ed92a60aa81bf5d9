#pragma once
// What the tests that run eelab as a process share: the text of a file its output went to, and
// the outcome of one run (exit code, -1 when it did not exit normally, and the two streams).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace eelab::test {

struct Outcome {
  int code;
  std::string out, err;
};

// The whole file, byte for byte ("" when it cannot be opened).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace eelab::test
