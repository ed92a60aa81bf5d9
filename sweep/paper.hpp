#pragma once
// `eelab paper`: the seed paper's studies (ROV Fig. 2; snake Figs. 3-6, Tables 2-3) as one
// batch of runs through the sweep engine, and the report that compares them with the paper.
// The grids and the paper's published numbers come from data/paper_grids.json (built in at
// compile time; another file can be given at run time), never from constants in this code.

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep/engine.hpp"

namespace eelab::sweep::paper {

// One row of Table 2 or 3: the extremes over one sub-figure's grid.
struct TableEntry {
  double max_es_j = 0, min_es_j = 0, max_cot = 0, min_cot = 0;
};

struct Subfigure {
  std::string id;  // "a", "b", "c"
  std::string note;
  nlohmann::json fixed = nlohmann::json::object();  // path → value, or {"body_waves": k}: δ = 360° k/(n−1)
  std::vector<nlohmann::json> axes;                 // sweep-file axes (grid.hpp)
};

struct Grids {
  std::string origin;  // where the document came from
  nlohmann::json solver;
  // --quick
  int quick_axis_count = 2;
  nlohmann::json quick_rov_fine_range;
  nlohmann::json quick_solver = nlohmann::json::object();  // merged over `solver` in quick mode
  // ROV
  nlohmann::json rov_base;
  std::string rov_axis;
  nlohmann::json rov_paper_range, rov_fine_range;
  std::string rov_paper_note;
  double rov_energy_min_j = 0, rov_energy_max_j = 0, rov_cot_min = 0, rov_cot_max = 0;
  std::string rov_source;
  // snake
  nlohmann::json snake_base;
  std::vector<int> links;
  std::vector<std::string> patterns;
  std::vector<Subfigure> subfigures;
  std::string snake_grid_note, tables_source;
  std::map<std::string, std::map<int, std::map<std::string, TableEntry>>> tables;  // pattern → n → sub-figure
};

// Throws ProblemError (422, /problems/invalid-paper-grids) naming the bad entry.
Grids parse_grids(const nlohmann::json& document, const std::string& origin);
const char* builtin_grids_text();  // data/paper_grids.json as it was at build time
Grids builtin_grids();

enum class Study { rov_paper_grid, rov_fine_grid, snake };
const char* study_file(Study s, const std::string& pattern = "");  // "rov_paper_grid.csv", "snake_eel.csv", ...

struct PointInfo {
  Study study = Study::snake;
  double tau_x_n = 0;              // ROV
  int links = 0;                   // snake
  std::string pattern, subfigure;  // snake
  std::size_t cell = 0;            // position within its sub-figure's grid (pairs runs across n and pattern)
  double alpha_deg = 0, omega_deg_s = 0, delta_deg = 0;
};

struct Plan {
  std::vector<Point> points;  // point i has index i
  std::vector<PointInfo> info;
};
// Every run of the studies; `quick` takes the coarse grids of the data file's "quick" entry.
Plan build_plan(const Grids& grids, bool quick);

struct Options {
  bool quick = false;
  unsigned jobs = 0;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s = 0.5;
  // Called with every finished row (one call at a time, from a worker) after it is recorded in
  // the outcome; the server stores each run as it finishes.
  std::function<void(const Point&, const Row&)> on_row;
  Runner runner;  // default: eelab::simulate (the server holds a CPU slot around it)
};

struct Outcome {
  Grids grids;
  bool quick = false;
  Plan plan;
  std::vector<std::optional<Row>> rows;  // by point index; empty for runs that never finished
  SweepSummary summary;
  std::string command;  // for the report
};

// Validates every point first (ProblemError on any invalid one), then runs them all.
Outcome run(const Grids& grids, const Options& options);

// DIR/report.md, DIR/report.json and one CSV per study; returns the paths written. Creates DIR.
std::vector<std::string> write_outputs(const Outcome& outcome, const std::string& dir);
std::string report_markdown(const Outcome& outcome);
// The same report as data, for the dashboard and scripts: the ROV runs, Tables 2-3 (the paper's
// entries beside eelab's extremes), every completed snake run, the verdicts of the claims and
// the markdown text. Shape: api/openapi.yaml, schema PaperReport.
nlohmann::json report_json(const Outcome& outcome);
// The study's rows as CSV text (rows in grid order, index = position in the study).
std::string study_csv(const Outcome& outcome, Study study, const std::string& pattern = "");

}  // namespace eelab::sweep::paper
