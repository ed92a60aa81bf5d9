// eelab optimize: the gait (or any request fields) that minimises an objective within a box,
// under constraints (NLopt), or the Pareto front of several objectives (pagmo2's NSGA-II), on the
// sweep engine. docs/optimization.md.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "api/input_file.hpp"
#include "api/json_text.hpp"
#include "api/problem.hpp"
#include "cli/commands.hpp"
#include "cli/usage.hpp"
#include "optimize/optimization.hpp"
#include "optimize/problem.hpp"

namespace eelab::cli {

namespace {

const char* kOptimizeHelp = R"(Usage: eelab optimize FILE|- [options]

Reads an optimization problem (JSON; FILE, or stdin for "-"), searches the box and prints one
result document (JSON) on stdout; progress on stderr. See docs/optimization.md.

  {"base": {<run request>},
   "vary": [{"path": "gait.alpha_deg", "min": 10, "max": 60},
            {"path": "gait.omega_deg_s", "min": 30, "max": 210},
            {"path": "gait.delta_deg", "min": 10, "max": 90}],
   "objective": "cot",
   "constraints": [{"field": "mean_speed_m_s", "min": 0.3}],
   "max_evaluations": 300, "seed": 1}

  vary          request field paths as for `eelab sweep` (links, gait.alpha_deg, thrust.tau[0],
                mission.hotel_w, ...); integer fields (links) are tried as integers
  objective     a result field, "-" in front to maximise: cot, energy_j, mean_power_w,
                -mean_speed_m_s, -endurance.range_m (needs a "mission" in base), ...
  objectives    two or more: a Pareto front (pagmo2 NSGA-II) instead of one optimum
  constraints   [{"field": F, "min": a, "max": b}] on result fields
  max_evaluations  10..10000 simulations (300)      seed  the random seed (1)
  evaluation_rtol  solver.rtol = atol of the evaluations (1e-6); the best point is run again
                   at the base request's own tolerance and that run is best.result
  method        {"global": "direct_l" | "crs2_lm" | "isres" | "mlsl_lds", "local": "auto" | "cobyla" |
                "bobyqa" | "none", "global_share": 0.2, "population": 24}

Output: best {x, request, result, objectives, meets_constraints, evaluation}, pareto (several
objectives: the non-dominated feasible points, sorted by the first objective), evaluations (every
point tried, in order), history (best feasible value of the first objective after each
evaluation), optimizer (library, algorithms, settings), problem, summary, version.

Options:
  --jobs N          sweep-engine threads (default: the number of cores)
  --documents       put every evaluation's request and result in the output
  --pretty          indent the output
  --quiet           no progress on stderr
  --print-problem   print the problem with its defaults filled in and exit
  --help            this text

Exit codes: 0 done, 1 no feasible point was found, 2 invalid input (a problem document on
stderr), 130 interrupted by Ctrl-C (the output has the evaluations so far).
)";

std::atomic<bool> g_interrupted{false};

void on_sigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);
}

api::Problem usage(const std::string& detail) { return usage_problem(detail, "optimize"); }

}  // namespace

int optimize_command(const std::vector<std::string>& args) {
  std::string file;
  unsigned jobs = 0;
  bool pretty = false, quiet = false, documents = false, print = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kOptimizeHelp;
      return 0;
    } else if (a == "--pretty") {
      pretty = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--documents") {
      documents = true;
    } else if (a == "--print-problem") {
      print = true;
    } else if (a == "--jobs") {
      if (i + 1 >= args.size()) return print_problem(usage("--jobs needs a value"));
      const auto n = parse_integer(args[++i], 1, 1024);
      if (!n) return print_problem(usage("--jobs needs an integer 1..1024, got \"" + args[i] + "\""));
      jobs = static_cast<unsigned>(*n);
    } else if (a.size() > 1 && a[0] == '-') {
      return print_problem(usage("unknown option \"" + a + "\""));
    } else if (file.empty()) {
      file = a;
    } else {
      return print_problem(usage("one problem file only (got \"" + file + "\" and \"" + a + "\")"));
    }
  }
  if (file.empty()) return print_problem(usage("a problem file is needed (or - for stdin)"));
  try {
    const api::InputFile in = api::read_input_file(file);
    if (!in.ok()) return print_problem(usage("cannot read \"" + file + "\": " + in.error));
    const optimize::Problem problem = optimize::parse_problem_text(in.text);
    if (print) {
      std::cout << api::dump_json_text(optimize::problem_json(problem), pretty ? 2 : -1) << "\n";
      return 0;
    }
    optimize::OptimizationOptions options;
    options.jobs = jobs;
    options.cancel = &g_interrupted;
    options.evaluation_documents = documents;
    const bool tty = isatty(STDERR_FILENO) != 0;
    double last = -1;
    if (!quiet)
      options.on_progress = [&](const optimize::Progress& p) {
        if (!tty && p.elapsed_s - last < 2 && p.evaluations < p.budget) return;
        last = p.elapsed_s;
        char line[200];
        std::snprintf(line, sizeof line, "optimize: %zu/%zu evaluations, best %s %s, %.0f s%s%s", p.evaluations,
                      p.budget, problem.objectives[0].field.c_str(),
                      p.best ? api::dump_json_text(*p.best).c_str() : "(none feasible yet)", p.elapsed_s,
                      p.eta_s ? ", ETA " : "",
                      p.eta_s ? (std::to_string(static_cast<long>(*p.eta_s)) + " s").c_str() : "");
        std::cerr << (tty ? "\r" : "") << line << (tty ? "\x1b[K" : "\n") << std::flush;
      };
    auto previous = std::signal(SIGINT, on_sigint);
    const nlohmann::json out = optimize::run_optimization(problem, options);
    std::signal(SIGINT, previous);
    if (!quiet && tty) std::cerr << "\n";
    std::cout << api::dump_json_text(out, pretty ? 2 : -1) << "\n";
    if (g_interrupted.load()) return 130;
    return out["best"].is_null() ? 1 : 0;
  } catch (const api::ProblemError& e) {
    return print_problem(e.problem());
  }
}

}  // namespace eelab::cli
