#pragma once
// The eelab subcommands. Each takes its arguments (after the subcommand name) and returns the
// process exit code: 0 success, 2 bad input (a problem document on stderr), 3 a run diverged.
// serve and optimize are programs of their own, eelab-serve and eelab-optimize
// (cli/serve_main.cpp, cli/optimize_main.cpp), which eelab runs (cli/sibling_program.hpp).
#include <string>
#include <vector>

namespace eelab::cli {
int simulate_command(const std::vector<std::string>& args);
int serve_command(const std::vector<std::string>& args);
// eelab worker: runs the shared PostgreSQL queue's runs (cli/worker_command.cpp).
int worker_command(const std::vector<std::string>& args);
int sweep_command(const std::vector<std::string>& args);     // eelab sweep (cli/sweep_command.cpp)
int paper_command(const std::vector<std::string>& args);     // eelab paper (cli/paper_command.cpp)
int optimize_command(const std::vector<std::string>& args);  // eelab optimize (cli/optimize_command.cpp)
}  // namespace eelab::cli
