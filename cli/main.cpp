// eelab: energy efficiency of underwater robots. See README.md and `eelab --help`.
#include <iostream>
#include <string>
#include <vector>

#include "api/version.hpp"
#include "cli/commands.hpp"
#include "cli/sibling_program.hpp"
#include "cli/usage.hpp"

namespace {
const char* kHelp = R"(eelab — energy efficiency of underwater robots (snake robot and ROV)

Usage:
  eelab simulate [FILE|-] [options]   run one simulation, print its result as JSON
  eelab serve [options]               the REST server on a SQLite or PostgreSQL run store (eelab serve --help)
  eelab worker --db postgresql://…    run the queued runs of a shared PostgreSQL store (eelab worker --help)
  eelab sweep [FILE] [AXES] [options] run a grid of simulations in parallel, rows to CSV/JSONL (eelab sweep --help)
  eelab paper --out DIR [--quick]     re-run the paper's studies, write DIR/report.{md,json} and CSVs (eelab paper --help)
  eelab optimize FILE                 the best gait in a box under constraints, or a Pareto front (eelab optimize --help)
  eelab --version                     print the version (release+commit)
  eelab --help                        this text

Run `eelab simulate --help` for the request fields, their units and limits.
Exit codes: 0 ok, 2 invalid input (RFC 9457 problem document on stderr), 3 the run diverged.
)";
const char* kNoCommand = "the command is one of simulate, serve, worker, sweep, paper, optimize";
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kHelp;
    if (args.empty()) return eelab::cli::print_problem(eelab::cli::usage_problem(kNoCommand, ""));
    return 0;
  }
  if (args[0] == "--version" || args[0] == "version") {
    std::cout << "eelab " << eelab::api::version_string() << "\n";
    return 0;
  }
  const std::string cmd = args[0];
  if (const char* program = eelab::cli::sibling_program(cmd))
    return eelab::cli::exec_sibling(program, argv[0], cmd, argv + 2);
  args.erase(args.begin());
  if (cmd == "simulate") return eelab::cli::simulate_command(args);
  if (cmd == "worker") return eelab::cli::worker_command(args);
  if (cmd == "sweep") return eelab::cli::sweep_command(args);
  if (cmd == "paper") return eelab::cli::paper_command(args);
  return eelab::cli::print_problem(eelab::cli::usage_problem("unknown command \"" + cmd + "\": " + kNoCommand, ""));
}
