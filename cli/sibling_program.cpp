#include "cli/sibling_program.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

namespace eelab::cli {

const char* sibling_program(const std::string& command) {
  if (command == "serve") return "eelab-serve";
  if (command == "optimize") return "eelab-optimize";
  return nullptr;
}

int exec_sibling(const char* program, const char* argv0, const std::string& command, char** argv_rest) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string path = ((ec ? std::filesystem::path(".") : self.parent_path()) / program).string();
  std::string name = std::string(argv0) + " " + command;
  std::vector<char*> argv{name.data()};
  for (char** a = argv_rest; *a; ++a) argv.push_back(*a);
  argv.push_back(nullptr);
  ::execv(path.c_str(), argv.data());
  const int err = errno;
  std::cerr << "eelab: `eelab " << command << "` is the program " << path
            << ", which cannot be run: " << std::strerror(err)
            << " (install it beside eelab, as scripts/build.sh builds it)\n";
  return 1;
}

}  // namespace eelab::cli
