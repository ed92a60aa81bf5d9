// eelab paper: re-run the seed paper's studies through the sweep engine and write the report.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "api/input_file.hpp"
#include "api/json_text.hpp"
#include "api/problem.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/usage.hpp"
#include "sweep/paper.hpp"
#include "sweep/progress_text.hpp"

namespace eelab::cli {

namespace {

const char* kPaperHelp = R"(Usage: eelab paper --out DIR [options]

Re-runs the studies of Kelasidi, Pettersen & Gravdahl, "Energy efficiency of underwater robots"
(IFAC MCMC 2015): the ROV over τx (Fig. 2) on the paper's apparent coarse grid and a fine grid,
and the snake robot for n = 5, 10, 20, lateral undulation and eel-like motion, sub-figures (a)-(c)
(Figs. 3-6, Tables 2-3). Writes DIR/report.md (Tables 2-3 side by side with the paper's, the ROV
comparison and the paper's claims checked PASS/FAIL), the same report as data in DIR/report.json,
and one CSV per study: rov_paper_grid.csv, rov_fine_grid.csv, snake_lateral.csv, snake_eel.csv.

The paper does not print its snake grids; the grids used are inferred and live, with the paper's
published values, in data/paper_grids.json (built into this binary; --grids reads another copy).

Options:
  --out DIR              output directory (created if needed)
  --quick                coarse grids (each free snake axis at its two ends, ROV fine grid at
                         1000 N, tolerances 1e-6): a smoke test of a few seconds, not the
                         reproduction
  --grids FILE           grids and published values to use instead of the built-in copy
  --jobs N               worker threads (default: the number of cores)
  --tol X                solver rtol = atol = X instead of the grids file's (1e-8 there;
                         1e-6 is about twice as fast, Es within 0.3 %: docs/sweeps.md)
  --quiet                no progress on stderr
  --progress-interval S  seconds between progress lines when stderr is not a terminal (5)
  --help                 this text

Exit codes: 0 done, 1 the output could not be written, 2 invalid input (a problem document on
stderr), 130 interrupted by Ctrl-C (the CSVs of the finished runs are written, the report is not).
)";

std::atomic<bool> g_interrupted{false};

void on_sigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);
}

int fail(const api::Problem& p) { return print_problem(p); }

api::Problem usage(const std::string& detail) { return usage_problem(detail, "paper"); }

}  // namespace

int paper_command(const std::vector<std::string>& args) {
  std::string out_dir, grids_path;
  bool quick = false, quiet = false;
  unsigned jobs = 0;
  double progress_interval = 5.0, tol = 0.0;
  std::string command = "eelab paper";  // the command line, as the report quotes it
  for (const std::string& a : args) command += " " + a;
  try {
    OptionReader r(args, "paper");
    while (r.next()) {
      if (r.is_help()) {
        std::cout << kPaperHelp;
        return 0;
      } else if (r.is({"--quick"})) {
        quick = true;
      } else if (r.is({"--quiet", "-q"})) {
        quiet = true;
      } else if (r.is({"--out"})) {
        out_dir = r.value();
      } else if (r.is({"--grids"})) {
        grids_path = r.value();
      } else if (r.is({"--tol"})) {
        tol = r.positive();
      } else if (r.is({"--jobs"})) {
        jobs = static_cast<unsigned>(r.integer(1, 1024));
      } else if (r.is({"--progress-interval"})) {
        progress_interval = r.positive(" of seconds");
      } else {
        r.fail("unknown argument \"" + r.arg() + "\"");
      }
    }
    if (out_dir.empty()) return fail(usage("--out DIR is required"));

    sweep::paper::Grids grids;
    if (grids_path.empty()) {
      grids = sweep::paper::builtin_grids();
    } else {
      const api::InputFile in = api::read_input_file(grids_path);
      if (!in.ok()) return fail(usage("cannot read \"" + grids_path + "\": " + in.error));
      nlohmann::json doc;
      api::JsonText parsed = api::parse_json_text(in.text);
      if (!parsed.ok()) return fail(api::malformed_json(parsed.error));
      doc = std::move(parsed.value);
      grids = sweep::paper::parse_grids(doc, grids_path);
    }

    // The directory before the runs: minutes of work must not end in "cannot create".
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) return fail(usage("--out \"" + out_dir + "\": cannot create the directory (" + ec.message() + ")"));

    if (tol > 0) {
      for (auto* solver : {&grids.solver, &grids.quick_solver}) {
        (*solver)["rtol"] = tol;
        (*solver)["atol"] = tol;
      }
    }
    const bool tty = !quiet && isatty(STDERR_FILENO);
    sweep::paper::Options opt;
    opt.quick = quick;
    opt.jobs = jobs;
    opt.cancel = &g_interrupted;
    opt.progress_interval_s = tty ? 0.2 : progress_interval;
    if (!quiet) {
      opt.on_progress = [&](const sweep::Progress& p) {
        if (tty) std::cerr << "\r" << sweep::progress_bar(p) << "\033[K" << (p.finished ? "\n" : "") << std::flush;
        else if (!p.finished) std::cerr << sweep::progress_line(p, "paper") << "\n";
      };
      std::cerr << "paper: " << (quick ? "quick grids" : "full grids") << " from " << grids.origin << "\n";
    }
    g_interrupted.store(false);
    auto previous = std::signal(SIGINT, on_sigint);
    sweep::paper::Outcome outcome;
    try {
      outcome = sweep::paper::run(grids, opt);
    } catch (...) {
      std::signal(SIGINT, previous);
      throw;
    }
    std::signal(SIGINT, previous);
    outcome.command = command;
    std::vector<std::string> written;
    try {
      written = sweep::paper::write_outputs(outcome, out_dir);
    } catch (const std::exception& e) {
      std::cerr << "eelab paper: " << e.what() << "\n";
      return 1;
    }
    if (!quiet) {
      char rate[64];
      std::snprintf(rate, sizeof rate, "%.1f",
                    outcome.summary.wall_time_s > 0 ? outcome.summary.done / outcome.summary.wall_time_s : 0.0);
      std::cerr << "paper: " << outcome.summary.done << " runs (" << outcome.summary.failed << " failed) in "
                << sweep::format_duration(outcome.summary.wall_time_s) << ", " << rate << " runs/s on "
                << outcome.summary.jobs << (outcome.summary.jobs == 1 ? " thread" : " threads") << "\n";
      for (const auto& w : written) std::cerr << "  wrote " << w << "\n";
    }
    if (outcome.summary.cancelled) {
      std::cerr << "paper: interrupted; the CSVs hold the " << outcome.summary.done
                << " finished runs, no report was written\n";
      return 130;
    }
    return 0;
  } catch (const api::ProblemError& e) {
    return fail(e.problem());
  }
}

}  // namespace eelab::cli
