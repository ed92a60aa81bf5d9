// The Markdown of the paper's claims (1) to (5) and of what changes with the ROV's reading:
// formats the Findings (sweep/paper_findings.hpp) and computes nothing.
#include <cmath>

#include "sweep/paper_findings.hpp"

namespace eelab::sweep::paper::report {

namespace {

std::string where(const Run* r) {
  return r ? std::string(r->info->pattern) + ", n = " + std::to_string(r->info->links) + ", (" + r->info->subfigure +
                 "), " + gait_text(*r)
           : std::string("—");
}

void claim1_markdown(std::ostream& md, const Grids& g, const Claim1& c) {
  md << "### (1) Eel-like motion is more efficient for n > 10, lateral undulation for n < 10\n\n";
  md << "Test: at every grid point (same n, sub-figure and gait values) compare the COT of the two patterns. "
        "PASS when eel-like motion has the lower COT at more than half of the points for every n > 10 and lateral "
        "undulation at more than half for every n < 10.\n\n";
  md << "| n | eel-like lower (all) |";
  for (const Subfigure& sf : g.subfigures) md << " (" << sf.id << ") |";
  md << " median COT_eel / COT_lateral | table-style, eelab: eel lower | table-style, paper: eel lower "
        "|\n|---:|---:|";
  for (std::size_t k = 0; k < g.subfigures.size(); ++k) md << "---:|";
  md << "---:|---:|---:|\n";
  for (const Claim1Row& row : c.rows) {
    md << "| " << row.n << " | " << row.wins << "/" << row.total << " (" << fixed(100 * row.frac, 0) << " %) |";
    for (const auto& [wins, total] : row.subs) md << " " << wins << "/" << total << " |";
    md << " " << fixed(row.median_ratio, 3) << " | " << row.our_wins << "/" << row.our_total << " | " << row.paper_wins
       << "/" << row.paper_total << " |\n";
  }
  md << "\nVerdict: " << verdict(c.pass) << (c.judged ? "" : " (no n above or below 10 with both patterns)")
     << ". (n = 10 is outside the claim and shown for information.)\n\n";
  md << "For comparison, the table-style reading the paper used (the 2 × " << g.subfigures.size()
     << " max and min Es of Tables 2-3 per n; eel-like lower in more than half for n > 10, in fewer than half for "
        "n < 10) gives "
     << (c.table_pass ? "PASS" : "FAIL") << " on eelab's extremes and " << (c.paper_table_pass ? "PASS" : "FAIL")
     << " on the paper's own tables. It compares 6 extreme values, not the gaits, so the verdict above is the "
        "one recorded.\n\n";
}

void claim2_markdown(std::ostream& md, const Grids& g, const Claim2& c) {
  md << "### (2) Energy and COT grow with the number of links\n\n";
  md << "Test: at every grid point (same pattern, sub-figure and grid position) check Es(n) and COT(n) increase "
        "strictly over n = ";
  for (std::size_t i = 0; i < g.links.size(); ++i) md << (i ? ", " : "") << g.links[i];
  md << ". (Sub-figure (a) has δ = 360°/(n−1), so there the gait changes with n as the paper's does.) PASS when "
        "both hold at every point.\n\n";
  md << "| pattern | fig. | Es grows | COT grows | paper's Tables: max/min Es grow | max/min COT grow "
        "|\n|---|---|---:|---:|---|---|\n";
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  for (const Claim2Row& row : c.rows)
    md << "| " << row.pattern << " | (" << row.sf->id << ") | " << row.energy_ok << "/" << row.total << " | "
       << row.cot_ok << "/" << row.total << " | " << yes(row.paper_grows[0]) << " / " << yes(row.paper_grows[1])
       << " | " << yes(row.paper_grows[2]) << " / " << yes(row.paper_grows[3]) << " |\n";
  md << "\nEs grows at " << c.energy_ok << "/" << c.total << " points (" << verdict(c.energy) << "), COT at "
     << c.cot_ok << "/" << c.total << " (" << verdict(c.cot) << "). Verdict: " << verdict(c.energy && c.cot) << ".";
  if (!c.energy_breaks.empty()) {
    md << " Where Es does not grow: ";
    for (std::size_t i = 0; i < c.energy_breaks.size() && i < 5; ++i) {
      const EnergyBreak& b = c.energy_breaks[i];
      md << (i ? "; " : "") << b.pattern << ", (" << b.sub << "), " << gait_text(*b.seq.back()) << ": Es";
      for (const Run* r : b.seq) md << " " << num(r->e(), 4) << " (n = " << r->info->links << ")";
    }
    if (c.energy_breaks.size() > 5) md << "; ...";
    md << ".";
  }
  md << " COT = Es / (n m g d) divides by the mass n m, so it grows with n only where Es grows faster than n "
        "(compare the paper's own columns at the right).\n\n";
}

void claim3_markdown(std::ostream& md, const Data& d, const Claim3& c) {
  md << "### (3) Every snake gait's COT is below the ROV's lowest COT\n\n";
  md << "Highest snake COT: " << (c.cot_max ? num(c.cot_max->cot(), 5) : "—") << " (" << where(c.cot_max) << ").\n\n";
  md << "| ROV's lowest COT | value | verdict |\n|---|---:|---|\n";
  md << "| as printed in the paper | " << num(c.printed, 5) << " | " << verdict(c.pass_printed) << " |\n";
  md << "| physical (eelab, both τx grids) | " << num(c.physical, 5) << " | " << verdict(c.pass_physical) << " |\n\n";
  md << c.above << " of " << d.snake.size() << " snake runs have a COT at or above the ROV's physical minimum";
  if (!c.above_by.empty()) {
    md << ": ";
    bool first = true;
    for (const auto& [k, count] : c.above_by) {
      md << (first ? "" : ", ") << k << " " << count;
      first = false;
    }
  }
  md << ".\n\n";
  const auto& over = c.over_printed;
  if (!over.empty()) {
    md << "Against the printed value the verdict rests on " << over.size() << (over.size() == 1 ? " run" : " runs")
       << " of " << d.snake.size() << ": ";
    for (std::size_t i = 0; i < over.size() && i < 5; ++i)
      md << (i ? "; " : "") << where(over[i]) << " — COT " << num(over[i]->cot(), 4) << ", "
         << fixed(over[i]->time(), 1) << " s to 4 m at " << num(over[i]->speed(), 3) << " m/s";
    if (over.size() > 5) md << "; ...";
    md << ". Every other snake run has a COT below " << num(c.rest_max_cot, 4) << ".\n\n";
  }
}

void claim4_markdown(std::ostream& md, const Claim4& c) {
  md << "### (4) For both robots, slower motion gives lower COT\n\n";
  md << "Test, in each group of runs (one snake sub-figure for one n and pattern; one ROV τx grid): the run with the "
        "lowest COT is the slowest one, and Spearman's rank correlation ρ between speed and COT is positive. Speed: "
        "the snake's mean speed (4 m / time), the ROV's maximum surge velocity (Fig. 2a). PASS for a robot when "
        "every group passes; the claim needs both robots.\n\n";
  md << "| group | runs | ρ(speed, COT) | lowest COT at the slowest run | COT monotonic in speed "
        "|\n|---|---:|---:|---|---|\n";
  for (const SpeedGroup& s : c.groups)
    md << "| " << s.name << " | " << s.runs << " | " << fixed(s.rho, 3) << " | " << (s.at_slowest ? "yes" : "no")
       << " | " << (s.falls ? "no (" + std::to_string(s.falls) + " falls)" : std::string("yes")) << " |\n";
  md << "\nROV: " << c.rov_ok << "/" << c.rov_groups << " groups pass, lowest ρ " << fixed(c.rho_min_rov, 3) << " — "
     << verdict(c.rov_pass) << ". Snake: " << c.snake_ok << "/" << c.snake_groups << " groups pass, lowest ρ "
     << fixed(c.rho_min_snake, 3) << " — " << verdict(c.snake_pass)
     << ". Verdict: " << verdict(c.rov_pass && c.snake_pass) << ".";
  if (!c.failures.empty()) {
    md << " Failing groups: ";
    for (std::size_t i = 0; i < c.failures.size(); ++i) md << (i ? "; " : "") << c.failures[i];
    md << ".";
  }
  md << "\n\n";
}

void claim5_markdown(std::ostream& md, const Claim5& c) {
  md << "### (5) Every snake run uses less total energy over 4 m than the ROV\n\n";
  md << "Highest snake energy: " << (c.e_max ? num(c.e_max->e(), 5) : "—") << " J (" << where(c.e_max) << ").\n\n";
  md << "| ROV's lowest energy | value [J] | verdict |\n|---|---:|---|\n";
  md << "| as printed in the paper | " << num(c.printed, 5) << " | " << verdict(c.pass_printed) << " |\n";
  md << "| physical (eelab, both τx grids) | " << num(c.physical, 5) << " | " << verdict(c.pass_physical) << " |\n\n";
  if (c.e_max && std::isfinite(c.physical))
    md << "Even against the physical value the margin is a factor of " << fixed(c.physical / c.e_max->e(), 1)
       << ".\n\n";
}

void changes_markdown(std::ostream& md, const Findings& f) {
  const Grids& g = f.d.o.grids;
  md << "### What changes with the ROV's reading\n\n";
  for (const ReadingChange& c : f.changes) {
    const bool a = c.printed, b = c.physical;
    md << "- Claim (" << c.claim << "): " << (a ? "PASS" : "FAIL") << " against the printed ROV values, "
       << (b ? "PASS" : "FAIL") << " against the physical ones — ";
    if (a != b)
      md << "**the verdict changes.** The paper's conclusion rests on ROV energies about " << fixed(f.rov.factor_lo, 0)
         << " times the physical integral; with the physical values the claim " << (b ? "holds" : "does not hold")
         << ".\n";
    else md << "the verdict does not change";
    if (c.only_outliers) {
      md << " on this grid, but only because of the " << c.outliers << (c.outliers == 1 ? " run" : " runs")
         << " listed under (3). Without " << (c.outliers == 1 ? "it" : "them") << " the highest snake COT is "
         << num(f.c3.rest_max_cot, 4) << ": below the printed ROV minimum " << num(g.rov_cot_min, 5)
         << " (PASS) and above the physical one, " << num(f.rov.min_cot_physical, 4)
         << " (FAIL). For every other gait, **the verdict changes from PASS to FAIL** once the ROV's energy is the "
            "physical integral: the paper's conclusion that the snake robots have the lower COT rests on ROV "
            "energies about "
         << fixed(f.rov.factor_lo, 0) << " times too large.\n";
    } else if (a == b) {
      md << ".\n";
    }
  }
  md << "\n";
}

}  // namespace

void claims_markdown(std::ostream& md, const Findings& f) {
  const Data& d = f.d;
  md << "## The paper's claims, checked on this run\n\n";
  md << "Only runs that reached 4 m enter (" << d.snake.size() << " snake, " << d.rov_paper.size() + d.rov_fine.size()
     << " ROV; " << d.not_completed_snake << " snake and " << d.not_completed_rov << " ROV runs did not).\n\n";
  claim1_markdown(md, d.o.grids, f.c1);
  claim2_markdown(md, d.o.grids, f.c2);
  claim3_markdown(md, d, f.c3);
  claim4_markdown(md, f.c4);
  claim5_markdown(md, f.c5);
  changes_markdown(md, f);
}

}  // namespace eelab::sweep::paper::report
