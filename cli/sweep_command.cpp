// eelab sweep: a grid of runs (base request × axes) on a thread pool, one row per run to CSV or
// JSON Lines as the runs finish; resumable; Ctrl-C keeps every finished row.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "api/field_path.hpp"
#include "api/input_file.hpp"
#include "api/json_text.hpp"
#include "api/presets.hpp"
#include "api/problem.hpp"
#include "cli/cluster_sweep.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "cli/usage.hpp"
#include "sweep/grid.hpp"
#include "sweep/progress_text.hpp"
#include "sweep/row_io.hpp"

namespace eelab::cli {

namespace {

const char* kSweepHelp = R"(Usage: eelab sweep [FILE|-] [PATH=VALUES ...] [options]

Runs every point of the Cartesian product of the axes over a base run request, in parallel, and
writes one row per run as it finishes. FILE (or "-" for stdin) is either a sweep file
{"base": {...}, "axes": [...]} or a plain run request used as the base (see docs/sweeps.md).

Axes (PATH is a field path as for `eelab simulate --set`; a bare PATH=VALUES argument is an axis):
  links=5,10,20                a list (each item JSON if it parses, else a string)
  gait.pattern=lateral,eel
  gait.alpha_deg=10:90:10      lo:hi:step (values not beyond hi)
  gait.omega_deg_s=20:90#5     lo:hi#count (count evenly spaced values, both ends included)
  thrust.tau[0]=2000:8000:500

Options:
  --preset snake|rov     base = the paper's snake or ROV set-up (instead of FILE)
  --set PATH=VALUE       change one field of the base
  --axis PATH=VALUES     an axis (the same as a bare PATH=VALUES)
  --out FILE             write the rows to FILE (default: stdout). If FILE exists the sweep
                         resumes: rows already there (matched by request hash) are not rerun
  --overwrite            start FILE afresh instead of resuming
  --format csv|jsonl     row format (default: from --out, .jsonl/.ndjson → jsonl, else csv)
  --jobs N               worker threads (default: the number of cores)
  --invalid fail|row     a grid point whose request is invalid: fail before running anything
                         (default; exit 2 with a problem document naming the field) or write it
                         as a row with status "invalid"
  --dry-run              validate the grid and print its size and first points; run nothing
  --print-sweep          print the sweep file (base and axes with their values) and exit
  --quiet                no progress on stderr
  --progress-interval S  seconds between progress lines when stderr is not a terminal (5)
  --help                 this text

Row columns: index, the axes' values, status (completed | time_limit | diverged | invalid | error),
message, time_s, distance_m, energy_j, cot, mean_power_w, mean_speed_m_s, max_speed_m_s,
max_forward_speed_m_s, cycle_power_w, energy_balance_residual, steps, rhs_evals, jacobian_evals, failed_steps,
wall_time_s, request_hash. A failed run is a row, never the end of the sweep.

On workers, through a shared PostgreSQL store (docs/database.md, "The shared queue"):
  --db URL               postgresql://…: the sweep and its points go into the store, as runs for
                         `eelab worker` processes; the sweep id is the first line of stdout
  --slurm N              also submit an N-task Slurm job array of `eelab worker --exit-when-idle`
  --sbatch-arg ARG       passed to sbatch (repeatable), e.g. --sbatch-arg=--partition=long
  --worker-idle-s S      each task's --exit-when-idle (10)
  --wait                 return when every point has ended (exit 0 only if all completed)

Exit codes: 0 every point has its row, 1 the output could not be written, 2 invalid input (a
problem document on stderr), 130 interrupted by Ctrl-C (finished rows are kept; rerun the same
command to resume).
)";

std::atomic<bool> g_interrupted{false};

void on_sigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

int fail(const api::Problem& p) { return print_problem(p); }

api::Problem usage(const std::string& detail) { return usage_problem(detail, "sweep"); }

bool looks_like_sweep_file(const nlohmann::json& j) {
  return j.is_object() && (j.contains("axes") || j.contains("base")) && !j.contains("robot");
}

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  std::string file, preset, out_path, format_name, invalid_policy = "fail";
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::string> axis_args;
  bool overwrite = false, dry_run = false, print_sweep = false, quiet = false;
  unsigned jobs = 0;
  double progress_interval = 5.0;
  ClusterSweepOptions cluster;
  try {
    OptionReader r(args, "sweep");
    while (r.next()) {
      const std::string& a = r.arg();
      if (r.is_help()) {
        std::cout << kSweepHelp;
        return 0;
      } else if (a.rfind("--sbatch-arg=", 0) == 0) {
        cluster.sbatch_args.push_back(a.substr(std::string("--sbatch-arg=").size()));
      } else if (r.is({"--wait"})) {
        cluster.wait = true;
      } else if (r.is({"--db"})) {
        cluster.db = r.value();
      } else if (r.is({"--sbatch-arg"})) {
        cluster.sbatch_args.push_back(r.value());
      } else if (r.is({"--slurm"})) {
        cluster.slurm_tasks = static_cast<int>(r.integer(1, 100000));
      } else if (r.is({"--worker-idle-s"})) {
        cluster.worker_idle_s = static_cast<int>(r.integer(1, 100000));
      } else if (r.is({"--overwrite"})) {
        overwrite = true;
      } else if (r.is({"--dry-run"})) {
        dry_run = true;
      } else if (r.is({"--print-sweep"})) {
        print_sweep = true;
      } else if (r.is({"--quiet", "-q"})) {
        quiet = true;
      } else if (r.is({"--preset"})) {
        preset = r.value();
      } else if (r.is({"--set"})) {
        sets.push_back(r.path_value());
      } else if (r.is({"--axis"})) {
        axis_args.push_back(r.value());
      } else if (r.is({"--out"})) {
        out_path = r.value();
      } else if (r.is({"--format"})) {
        format_name = r.value();
      } else if (r.is({"--invalid"})) {
        const std::string& v = r.value();
        if (v != "fail" && v != "row") r.fail("--invalid is fail or row, got \"" + v + "\"");
        invalid_policy = v;
      } else if (r.is({"--jobs"})) {
        jobs = static_cast<unsigned>(r.integer(1, 1024));
      } else if (r.is({"--progress-interval"})) {
        progress_interval = r.positive(" of seconds");
      } else if (r.is_option()) {
        r.fail("unknown option \"" + a + "\"");
      } else if (a.find('=') != std::string::npos) {
        axis_args.push_back(a);
      } else if (file.empty()) {
        file = a;
      } else {
        r.fail("more than one input file given (an axis is PATH=VALUES)");
      }
    }
    if (!file.empty() && !preset.empty()) return fail(usage("give either FILE or --preset, not both"));
    if (file.empty() && preset.empty()) return fail(usage("no base request: give FILE, - for stdin, or --preset"));

    // The sweep: from the file (a sweep file or a run request) or a preset, then the command line.
    sweep::SweepSpec spec;
    if (!preset.empty()) {
      const nlohmann::json* named = api::preset_named(preset);
      if (!named) return fail(usage("unknown preset \"" + preset + "\" (" + api::preset_list() + ")"));
      spec.base = *named;
    } else {
      const api::InputFile in = api::read_input_file(file);
      if (!in.ok()) return fail(usage("cannot read \"" + file + "\": " + in.error));
      nlohmann::json j;
      api::JsonText parsed = api::parse_json_text(in.text);
      if (!parsed.ok()) return fail(api::malformed_json(parsed.error));
      j = std::move(parsed.value);
      if (looks_like_sweep_file(j)) spec = sweep::parse_sweep_spec(j);
      else if (j.is_object()) spec.base = j;
      else return fail(api::invalid_fields({{"", j, "a sweep file or a run request, a JSON object"}}));
    }
    if (!sets.empty()) {
      const nlohmann::json defaults = api::default_request_for(spec.base);
      for (const auto& [path, text] : sets) {
        try {
          api::set_field(spec.base, path, api::parse_value(text), defaults);
        } catch (const std::exception& e) {
          return fail(usage(std::string("--set ") + path + ": " + e.what()));
        }
      }
    }
    for (const std::string& a : axis_args) spec.axes.push_back(sweep::parse_axis(a));
    sweep::check_axes(spec.axes);
    sweep::grid_size(spec.axes);
    if (print_sweep) {
      std::cout << api::dump_json_text(sweep::sweep_spec_json(spec), 2) << "\n";
      return 0;
    }

    // Every point validated before anything runs.
    const std::vector<sweep::Point> points = sweep::expand(spec);
    if (invalid_policy == "fail") sweep::require_valid(points);
    std::vector<std::string> labels;
    for (const auto& a : spec.axes) labels.push_back(a.path);
    if (dry_run) {
      std::size_t invalid = 0;
      for (const auto& p : points) invalid += p.problem.has_value();
      std::cout << points.size() << (points.size() == 1 ? " point" : " points");
      if (invalid) std::cout << " (" << invalid << " invalid)";
      std::cout << ", " << spec.axes.size() << (spec.axes.size() == 1 ? " axis" : " axes") << "\n";
      for (std::size_t i = 0; i < points.size() && i < 10; ++i) {
        std::cout << "  " << i << ":";
        for (const auto& [name, v] : points[i].columns) std::cout << " " << name << "=" << sweep::cell_text(v);
        std::cout << "  " << (points[i].problem ? "invalid" : points[i].hash) << "\n";
      }
      if (points.size() > 10) std::cout << "  ...\n";
      return 0;
    }

    if ((cluster.slurm_tasks > 0 || cluster.wait) && cluster.db.empty())
      return fail(usage("--slurm and --wait need --db postgresql://… (a sweep on workers)"));
    if (!cluster.db.empty()) return run_cluster_sweep(spec, points, cluster);

    // Output, resuming when it exists.
    const sweep::OutputFormat format = !format_name.empty() ? sweep::parse_output_format(format_name)
                                       : out_path.empty()   ? sweep::OutputFormat::csv
                                                            : sweep::format_for_path(out_path);
    std::ofstream file_out;
    std::ostream* out = &std::cout;
    std::unordered_set<std::string> skip;
    std::size_t existing_rows = 0;
    bool header = true;
    if (!out_path.empty()) {
      const sweep::ExistingRows ex = overwrite ? sweep::ExistingRows{} : sweep::read_existing_rows(out_path, format);
      if (ex.exists) {
        if (format == sweep::OutputFormat::csv && !ex.header.empty() && ex.header != sweep::csv_header(labels)) {
          std::string have, want;
          for (const auto& h : ex.header) have += (have.empty() ? "" : ",") + h;
          for (const auto& h : sweep::csv_header(labels)) want += (want.empty() ? "" : ",") + h;
          sweep::sweep_error("out", out_path,
                             "the file's columns (" + have + ") are not this sweep's (" + want +
                                 "); use --overwrite or another --out");
        }
        if (ex.torn_tail) std::filesystem::resize_file(out_path, ex.complete_bytes);
        for (const auto& p : points)
          if (ex.done.count(p.hash)) skip.insert(p.hash);
        existing_rows = ex.rows;
        header = format == sweep::OutputFormat::csv && ex.header.empty();
      }
      file_out.open(out_path, ex.exists ? std::ios::binary | std::ios::app : std::ios::binary | std::ios::trunc);
      if (!file_out) return fail(usage("cannot write \"" + out_path + "\""));
      out = &file_out;
    } else {
      header = format == sweep::OutputFormat::csv;
    }
    auto writer = sweep::make_row_writer(*out, format, labels, header);

    const bool tty = !quiet && isatty(STDERR_FILENO);
    std::size_t will_skip = 0;
    for (const auto& p : points) will_skip += skip.count(p.hash);
    if (!quiet) {
      const unsigned threads = jobs ? jobs : std::max(1u, std::thread::hardware_concurrency());
      std::cerr << "sweep: " << points.size() << " points";
      if (existing_rows) std::cerr << ", " << will_skip << " already in " << out_path << " (resuming)";
      std::cerr << ", " << points.size() - will_skip << " to run on " << threads
                << (threads == 1 ? " thread" : " threads") << "\n";
    }

    sweep::SweepOptions opt;
    opt.jobs = jobs;
    opt.cancel = &g_interrupted;
    opt.skip_hashes = std::move(skip);
    opt.on_row = [&](const sweep::Row& row) { writer->write(row); };
    opt.progress_interval_s = tty ? 0.2 : progress_interval;
    if (!quiet) {
      opt.on_progress = [&](const sweep::Progress& p) {
        if (tty) {
          std::cerr << "\r" << sweep::progress_bar(p) << "\033[K" << (p.finished ? "\n" : "") << std::flush;
        } else if (!p.finished) {
          std::cerr << sweep::progress_line(p) << "\n";
        }
      };
    }
    g_interrupted.store(false);
    auto previous = std::signal(SIGINT, on_sigint);
    sweep::SweepSummary summary;
    try {
      summary = sweep::run_sweep(points, opt);
    } catch (const std::exception& e) {
      std::signal(SIGINT, previous);
      std::cerr << "eelab sweep: " << e.what() << "\n";
      return 1;
    }
    std::signal(SIGINT, previous);
    const std::string where = out_path.empty() ? "stdout" : out_path;
    if (!quiet) {
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.1f", summary.wall_time_s > 0 ? summary.done / summary.wall_time_s : 0.0);
      std::cerr << "sweep: " << summary.done << " rows written to " << where << " (" << summary.failed << " failed), "
                << summary.skipped << " skipped, " << sweep::format_duration(summary.wall_time_s) << ", " << rate
                << " runs/s\n";
    }
    if (summary.cancelled) {
      std::cerr << "sweep: interrupted; " << summary.done << " finished rows kept in " << where << ", "
                << summary.interrupted + summary.not_started << " runs left"
                << (out_path.empty() ? "" : " (rerun the same command to resume)") << "\n";
      return 130;
    }
    return 0;
  } catch (const api::ProblemError& e) {
    return fail(e.problem());
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "eelab sweep: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace eelab::cli
