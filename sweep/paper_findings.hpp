#pragma once
// The findings of `eelab paper`'s report as data, internal to sweep/: what the ROV study shows
// (paper_findings_rov.cpp), the snake tables beside the paper's (paper_findings_snake.cpp) and
// one function per claim of the paper (paper_findings_snake.cpp: claims 1-2,
// paper_findings_claims.cpp: claims 3-5). Nothing here writes text: the Markdown
// (paper_report_markdown*.cpp) and the JSON (paper_report_json.cpp) only format a Findings.
// Every Run pointer points into the Findings' own Data, so a Findings is neither copied nor moved.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep/paper_report_parts.hpp"

namespace eelab::sweep::paper::report {

// ---------------------------------------------------------------- ROV (Fig. 2)
struct RovFindings {
  const Run *emin = nullptr, *emax = nullptr, *lo = nullptr, *hi = nullptr;  // paper grid: extremes and ends
  const Run *fine_emin = nullptr, *fine_emax = nullptr;
  double factor_lo = kNaN, factor_hi = kNaN, ratio_ours = kNaN, ratio_paper = kNaN;
  double min_cot_physical = kNaN;  // over both grids
  // The fine grid: the steps where the energy falls (the runs before and after), the largest fall.
  std::vector<std::pair<const Run*, const Run*>> fine_drops;
  std::size_t worst_drop = 0;  // index into fine_drops
  // Evenly stepped sub-grids of the fine grid [lo, hi]: their steps, split by whether they put
  // the minimum energy at lo and the maximum at hi as the paper has them.
  double fine_lo = kNaN, fine_hi = kNaN;
  std::vector<double> consistent_steps, inconsistent_steps;
};
RovFindings rov_findings(const Data& d);

// ---------------------------------------------------------------- snake tables (Tables 2-3)
inline constexpr const char* kQuantities[4] = {"max Es", "min Es", "max COT", "min COT"};

struct GridAxis {
  std::string path;
  std::vector<double> values;  // sorted, distinct
};
struct GridLine {  // one sub-figure's grid
  const Subfigure* sf;
  std::vector<GridAxis> axes;
  std::size_t runs = 0;  // per (n, pattern)
};
struct TableLine {  // one (n, sub-figure) entry of a table
  int n = 0;
  const Subfigure* sf;
  std::string figure;  // "3a/4a"
  const TableEntry* paper;
  bool has_runs = false;
  std::array<Run, 4> ext{};  // the runs with eelab's extremes, in kQuantities order
  std::array<double, 4> ours{kNaN, kNaN, kNaN, kNaN}, paper_values{}, rel{kNaN, kNaN, kNaN, kNaN};
};
struct SnakeTable {
  int number = 0;  // 2 (lateral), 3 (eel)
  std::string pattern;
  std::vector<TableLine> lines;
};
struct WorstEntry {
  std::string quantity, pattern, sub;
  int n = 0;
  double paper = kNaN, ours = kNaN, rel = kNaN;
  Run run{};
};
struct SlowGait {  // time to 4 m above 5 × the median of its sub-figure
  std::string pattern, sub;
  int n = 0;
  Run run;
  double median_time = kNaN;
};
struct TableFindings {
  std::vector<GridLine> grids;
  std::vector<SnakeTable> tables;
  std::vector<double> abs_rel;  // every compared entry
  double median_abs_rel = kNaN;
  std::size_t within_15 = 0, within_40 = 0, within_100 = 0;
  std::vector<std::pair<std::string, double>> median_by_quantity;  // kQuantities order, those compared
  std::optional<WorstEntry> worst;
  std::vector<SlowGait> slow;
};
TableFindings table_findings(const Data& d);

// ---------------------------------------------------------------- the claims
// (1) eel-like motion more efficient for n > 10, lateral undulation for n < 10.
struct Claim1Row {
  int n = 0;
  std::size_t wins = 0, total = 0;                                           // eel-like lower, paired grid points
  std::vector<std::pair<std::size_t, std::size_t>> subs;                     // wins/total per sub-figure (grid order)
  double frac = kNaN, median_ratio = kNaN;                                   // COT_eel / COT_lateral
  std::size_t our_wins = 0, our_total = 0, paper_wins = 0, paper_total = 0;  // table-style
};
struct Claim1 {
  std::vector<Claim1Row> rows;
  bool pass = false, judged = false, table_pass = true, paper_table_pass = true;
};
Claim1 claim1(const Data& d);

// (2) Es and COT grow with n, pointwise.
struct Claim2Row {
  std::string pattern;
  const Subfigure* sf;
  std::size_t energy_ok = 0, cot_ok = 0, total = 0;
  std::array<bool, 4> paper_grows{};  // the paper's tables, kQuantities order
};
struct EnergyBreak {
  std::string pattern, sub;
  std::vector<const Run*> seq;  // by n, ascending
};
struct Claim2 {
  std::vector<Claim2Row> rows;
  std::size_t energy_ok = 0, cot_ok = 0, total = 0;
  std::vector<EnergyBreak> energy_breaks;
  bool energy = false, cot = false;
};
Claim2 claim2(const Data& d);

// (3) every snake COT below the ROV's lowest.
struct Claim3 {
  const Run* cot_max = nullptr;  // the highest snake COT
  double printed = kNaN, physical = kNaN;
  bool pass_printed = false, pass_physical = false;
  std::size_t above = 0;                        // at or above the physical minimum
  std::map<std::string, std::size_t> above_by;  // "lateral n=10 (a)" → runs
  std::vector<const Run*> over_printed;         // at or above the printed minimum
  double rest_max_cot = kNaN;                   // the highest snake COT without them
};
Claim3 claim3(const Data& d, const RovFindings& rf);

// (4) slower motion, lower COT, for both robots.
struct SpeedGroup {
  std::string name;
  std::size_t runs = 0, falls = 0;
  double rho = kNaN;
  bool at_slowest = false, pass = false;
  bool rov = false;
};
struct Claim4 {
  std::vector<SpeedGroup> groups;
  std::size_t rov_groups = 0, rov_ok = 0, snake_groups = 0, snake_ok = 0;
  double rho_min_rov = 1, rho_min_snake = 1;
  bool rov_pass = false, snake_pass = false;
  std::vector<std::string> failures;
};
Claim4 claim4(const Data& d);

// (5) every snake run uses less energy than the ROV.
struct Claim5 {
  const Run* e_max = nullptr;  // the highest snake energy
  double printed = kNaN, physical = kNaN;
  bool pass_printed = false, pass_physical = false;
};
Claim5 claim5(const Data& d, const RovFindings& rf);

// Claims 3 and 5 against the ROV's printed and physical values.
struct ReadingChange {
  std::string claim;  // "3", "5"
  bool printed = false, physical = false;
  // Claim 3 fails against both only because of the runs over the printed minimum.
  bool only_outliers = false;
  std::size_t outliers = 0;
};
std::vector<ReadingChange> reading_changes(const Data& d, const RovFindings& rf, const Claim3& c3, const Claim5& c5);

// The rows of the summary of verdicts (markdown and JSON): the claim, which ROV reading it is
// judged against (claims 3 and 5 compare with the ROV) and its key in Findings::verdicts.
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

// Everything the report says, computed once.
struct Findings {
  explicit Findings(const Outcome& o);
  Findings(const Findings&) = delete;
  Findings& operator=(const Findings&) = delete;

  Data d;
  RovFindings rov;
  TableFindings tables;
  Claim1 c1;
  Claim2 c2;
  Claim3 c3;
  Claim4 c4;
  Claim5 c5;
  std::vector<ReadingChange> changes;
  std::map<std::string, bool> verdicts;  // by ClaimLine::key
  bool verdict(const char* key) const { return verdicts.at(key); }
};

// The Markdown of the claims (paper_report_markdown_claims.cpp).
void claims_markdown(std::ostream& md, const Findings& f);

}  // namespace eelab::sweep::paper::report

namespace eelab::sweep::paper {
// The writers: they format a Findings and compute nothing (sweep/paper.hpp has the Outcome forms).
std::string report_markdown(const report::Findings& f);  // paper_report_markdown.cpp
nlohmann::json report_json(const report::Findings& f);   // paper_report_json.cpp
}  // namespace eelab::sweep::paper
