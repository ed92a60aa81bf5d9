#pragma once
// The parts of `eelab paper`'s report (sweep/paper_report.cpp writes the Markdown and the JSON
// from them), internal to sweep/: the runs of an outcome grouped by study (Data), the number
// formats of the tables, and one section per file: the ROV (paper_report_rov.cpp), the snake
// tables (paper_report_tables.cpp) and the paper's claims (paper_report_claims.cpp). Each section
// computes its findings and writes its Markdown in one pass; the findings it returns
// (RovFindings, TableStats, ClaimVerdicts) are what the summary and the JSON are made from.
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sweep/paper.hpp"

namespace eelab::sweep::paper::report {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Significant-digit format without the "e+05" noise: 2.2574e5, 0.0451, 5634.9.
std::string num(double v, int sig = 5);
std::string pct(double rel);  // "+1.2 %"
std::string fixed(double v, int decimals);
std::string verdict(bool pass);  // "**PASS**" / "**FAIL**"
double rel(double ours, double paper);

struct Run {
  const PointInfo* info;
  const Row* row;
  double e() const { return row->result->energy_j; }
  double cot() const { return row->result->cot.value_or(kNaN); }
  double speed() const { return row->result->mean_speed_m_s; }
  double surge() const { return row->result->max_forward_speed_m_s; }
  double time() const { return row->result->time_s; }
};

inline bool usable(const std::optional<Row>& r) { return r && r->status == "completed" && r->result && r->result->cot; }

struct Data {
  const Outcome& o;
  std::vector<Run> rov_paper, rov_fine, snake;  // completed runs
  std::map<std::string, std::size_t> status_count;
  std::size_t not_completed_snake = 0, not_completed_rov = 0;

  explicit Data(const Outcome& out) : o(out) {
    for (std::size_t i = 0; i < o.plan.points.size(); ++i) {
      const PointInfo& info = o.plan.info[i];
      const auto& row = o.rows[i];
      ++status_count[row ? row->status : "not run"];
      if (!usable(row)) {
        (info.study == Study::snake ? not_completed_snake : not_completed_rov)++;
        continue;
      }
      Run r{&info, &*row};
      if (info.study == Study::rov_paper_grid) rov_paper.push_back(r);
      else if (info.study == Study::rov_fine_grid) rov_fine.push_back(r);
      else snake.push_back(r);
    }
  }
  std::vector<Run> group(const std::string& pattern, int n, const std::string& sub) const {
    std::vector<Run> g;
    for (const Run& r : snake)
      if (r.info->pattern == pattern && r.info->links == n && r.info->subfigure == sub) g.push_back(r);
    return g;
  }
  const Run* cell(const std::string& pattern, int n, const std::string& sub, std::size_t c) const {
    for (const Run& r : snake)
      if (r.info->pattern == pattern && r.info->links == n && r.info->subfigure == sub && r.info->cell == c) return &r;
    return nullptr;
  }
  std::size_t cells(const std::string& sub) const {
    std::size_t m = 0;
    for (std::size_t i = 0; i < o.plan.info.size(); ++i)
      if (o.plan.info[i].study == Study::snake && o.plan.info[i].subfigure == sub)
        m = std::max(m, o.plan.info[i].cell + 1);
    return m;
  }
};

template <class F>
const Run* arg_best(const std::vector<Run>& runs, F value, bool want_max) {
  const Run* best = nullptr;
  for (const Run& r : runs)
    if (!best || (want_max ? value(r) > value(*best) : value(r) < value(*best))) best = &r;
  return best;
}

std::string gait_text(const Run& r);
std::string range_text(const nlohmann::json& range);
std::string solver_text(const Outcome& o);
// The clock time: "2026-12-12 16:08:12 UTC" for people (the markdown), RFC 3339 for the JSON.
std::string utc_now(const char* format = "%Y-%m-%d %H:%M:%S UTC");

// ROV (paper_report_rov.cpp)
struct RovFindings {
  const Run *emin = nullptr, *emax = nullptr, *lo = nullptr, *hi = nullptr;  // paper grid: extremes and ends
  const Run *fine_emin = nullptr, *fine_emax = nullptr;
  double factor_lo = kNaN, factor_hi = kNaN, ratio_ours = kNaN, ratio_paper = kNaN;
  double min_cot_physical = kNaN;  // over both grids
};

RovFindings rov_findings(const Data& d);
void rov_section(std::ostream& md, const Data& d, const RovFindings& f);

// Snake tables (paper_report_tables.cpp)
struct TableStats {
  std::vector<double> abs_rel;  // every compared entry
  std::map<std::string, std::vector<double>> by_quantity;
  double worst = 0;
  std::string worst_text;
};

void snake_tables(std::ostream& md, const Data& d, TableStats& ts);

// Claims (paper_report_claims.cpp)
struct ClaimVerdicts {
  std::map<std::string, bool> v;                        // "3 printed", "3 physical", ...
  std::map<std::string, std::size_t> printed_outliers;  // runs that fail a claim against the printed ROV value
  double rest_max_cot = kNaN;                           // the highest snake COT without them
};

void claims(std::ostream& md, const Data& d, const RovFindings& rf, ClaimVerdicts& cv);

// The rows of the summary of verdicts (markdown and JSON): the claim, which ROV reading it is
// judged against (claims 3 and 5 compare with the ROV) and its key in ClaimVerdicts.
struct ClaimLine {
  const char* id;
  const char* text;
  const char* against;  // nullptr, "printed" or "physical"
  const char* key;
};
inline constexpr ClaimLine kClaimLines[] = {
    {"1", "(1) eel-like better for n > 10, lateral for n < 10", nullptr, "1"},
    {"2", "(2) Es grows with n", nullptr, "2 energy"},
    {"2", "(2) COT grows with n", nullptr, "2 cot"},
    {"3", "(3) snake COT below the ROV's lowest", "printed", "3 printed"},
    {"3", "(3) snake COT below the ROV's lowest", "physical", "3 physical"},
    {"4", "(4) slower motion, lower COT (both robots)", nullptr, "4"},
    {"5", "(5) snake energy below the ROV's", "printed", "5 printed"},
    {"5", "(5) snake energy below the ROV's", "physical", "5 physical"},
};

}  // namespace eelab::sweep::paper::report
