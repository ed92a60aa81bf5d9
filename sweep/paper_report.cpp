// The Markdown and JSON reports of `eelab paper`: every number in their tables is computed from
// the rows of this run (the sections in sweep/paper_report_*.cpp); the paper's numbers come from
// the grids document (data/paper_grids.json).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "api/version.hpp"
#include "sweep/paper.hpp"
#include "sweep/paper_report_parts.hpp"
#include "sweep/progress_text.hpp"
#include "sweep/stats.hpp"

namespace eelab::sweep::paper {

using namespace report;

std::string report_markdown(const Outcome& o) {
  std::ostringstream md;
  const Data d(o);
  const Grids& g = o.grids;
  const double wall = o.summary.wall_time_s;
  md << "# eelab paper — Kelasidi, Pettersen & Gravdahl, \"Energy efficiency of underwater robots\" (IFAC MCMC "
        "2015)\n\n";
  if (o.quick)
    md << "> **Quick mode**: coarse grids (a smoke test). The numbers below are not the reproduction; run `eelab "
          "paper` "
          "without `--quick` for that.\n\n";
  md << "## Run\n\n| | |\n|---|---|\n";
  md << "| eelab version | " << api::version_string() << " |\n";
  if (!o.command.empty()) md << "| command | `" << o.command << "` |\n";
  md << "| generated | " << utc_now() << " |\n";
  md << "| grids and published values | " << g.origin << " |\n";
  md << "| solver | " << solver_text(o) << " (the paper: MATLAB ode23tb, rtol = atol = 1e-4) |\n";
  md << "| runs | " << o.plan.points.size() << " (ROV " << d.rov_paper.size() << " on the paper's grid + "
     << d.rov_fine.size() << " on the fine grid; snake " << d.snake.size() + d.not_completed_snake << ") |\n";
  md << "| statuses | ";
  bool first = true;
  for (const auto& [s, c] : d.status_count) {
    md << (first ? "" : ", ") << s << " " << c;
    first = false;
  }
  md << " |\n";
  md << "| threads | " << o.summary.jobs << " |\n";
  md << "| wall time | " << fixed(wall, 2) << " s ("
     << fixed(wall > 0 ? static_cast<double>(o.summary.done) / wall : 0.0, 1) << " runs/s) |\n\n";

  const RovFindings rf = rov_findings(d);
  rov_section(md, d, rf);
  TableStats ts;
  snake_tables(md, d, ts);
  ClaimVerdicts cv;
  claims(md, d, rf, cv);

  md << "## Summary of verdicts\n\n| claim | verdict |\n|---|---|\n";
  for (const ClaimLine& c : kClaimLines)
    md << "| " << c.text << (c.against ? std::string(" — ") + c.against + " ROV values" : "") << " | "
       << verdict(cv.v[c.key]) << " |\n";
  md << "\n";

  md << "## Files\n\n";
  md << "- `" << study_file(Study::rov_paper_grid) << "`, `" << study_file(Study::rov_fine_grid)
     << "`: one row per ROV run\n";
  for (const std::string& p : g.patterns)
    md << "- `" << study_file(Study::snake, p) << "`: one row per snake run (" << p << ")\n";
  md << "\nColumns as for `eelab sweep` (docs/sweeps.md); max_forward_speed_m_s is the ROV's surge velocity u and the "
        "snake's forward velocity v̄ₜ. Each row's request_hash identifies its complete run request.\n";
  return md.str();
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json rov_rows(const std::vector<Run>& runs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Run& r : runs)
    rows.push_back({{"tau_x_n", r.info->tau_x_n},
                    {"time_s", r.time()},
                    {"max_surge_m_s", r.surge()},
                    {"mean_speed_m_s", r.speed()},
                    {"energy_j", r.e()},
                    {"cot", number_or_null(r.cot())}});
  return rows;
}

nlohmann::json entry_json(double max_es, double min_es, double max_cot, double min_cot) {
  return {{"max_es_j", number_or_null(max_es)},
          {"min_es_j", number_or_null(min_es)},
          {"max_cot", number_or_null(max_cot)},
          {"min_cot", number_or_null(min_cot)}};
}

}  // namespace

nlohmann::json report_json(const Outcome& o) {
  using nlohmann::json;
  const Data d(o);
  const Grids& g = o.grids;
  const RovFindings rf = rov_findings(d);
  // The verdicts and the agreement statistics come from the same code as the markdown report.
  std::ostringstream discard;
  TableStats ts;
  snake_tables(discard, d, ts);
  ClaimVerdicts cv;
  claims(discard, d, rf, cv);

  json statuses = json::object();
  for (const auto& [status, count] : d.status_count) statuses[status] = count;

  json rov = {{"paper",
               {{"energy_min_j", g.rov_energy_min_j},
                {"energy_max_j", g.rov_energy_max_j},
                {"cot_min", g.rov_cot_min},
                {"cot_max", g.rov_cot_max},
                {"source", g.rov_source}}},
              {"paper_grid", rov_rows(d.rov_paper)},
              {"fine_grid", rov_rows(d.rov_fine)},
              {"factor_at_min_tau", number_or_null(rf.factor_lo)},
              {"factor_at_max_tau", number_or_null(rf.factor_hi)},
              {"min_cot_physical", number_or_null(rf.min_cot_physical)}};

  json tables = json::array();
  int table_no = 2;
  for (const std::string& pattern : g.patterns) {
    const int number = pattern == "lateral" ? 2 : pattern == "eel" ? 3 : table_no;
    ++table_no;
    for (int n : g.links)
      for (const Subfigure& sf : g.subfigures) {
        const TableEntry& p = g.tables.at(pattern).at(n).at(sf.id);
        const auto grp = d.group(pattern, n, sf.id);
        json ours = nullptr;
        if (!grp.empty()) {
          auto e = [](const Run& r) { return r.e(); };
          auto c = [](const Run& r) { return r.cot(); };
          ours = entry_json(arg_best(grp, e, true)->e(), arg_best(grp, e, false)->e(), arg_best(grp, c, true)->cot(),
                            arg_best(grp, c, false)->cot());
        }
        const std::string fig = pattern == "lateral" ? "3" + sf.id + "/4" + sf.id : "5" + sf.id + "/6" + sf.id;
        tables.push_back({{"table", number},
                          {"pattern", pattern},
                          {"links", n},
                          {"subfigure", sf.id},
                          {"figure", fig},
                          {"paper", entry_json(p.max_es_j, p.min_es_j, p.max_cot, p.min_cot)},
                          {"eelab", ours}});
      }
  }

  json snake_runs = json::array();
  for (const Run& r : d.snake)
    snake_runs.push_back({{"links", r.info->links},
                          {"pattern", r.info->pattern},
                          {"subfigure", r.info->subfigure},
                          {"alpha_deg", r.info->alpha_deg},
                          {"omega_deg_s", r.info->omega_deg_s},
                          {"delta_deg", r.info->delta_deg},
                          {"time_s", r.time()},
                          {"energy_j", r.e()},
                          {"cot", number_or_null(r.cot())},
                          {"mean_speed_m_s", r.speed()}});

  json claim_list = json::array();
  for (const ClaimLine& c : kClaimLines)
    claim_list.push_back({{"id", c.id},
                          {"claim", c.text},
                          {"against", c.against ? json(c.against) : json(nullptr)},
                          {"pass", cv.v[c.key]}});

  return {{"quick", o.quick},
          {"version", api::version_string()},
          {"generated_at", utc_now("%Y-%m-%dT%H:%M:%SZ")},
          {"grids_origin", g.origin},
          {"solver", solver_text(o)},
          {"runs", o.plan.points.size()},
          {"statuses", statuses},
          {"wall_time_s", o.summary.wall_time_s},
          {"rov", rov},
          {"tables", tables},
          {"table_agreement",
           {{"entries", ts.abs_rel.size()},
            {"median_abs_rel", ts.abs_rel.empty() ? json(nullptr) : json(median(ts.abs_rel))}}},
          {"snake_runs", snake_runs},
          {"claims", claim_list},
          {"markdown", report_markdown(o)}};
}

}  // namespace eelab::sweep::paper
