// The JSON report of `eelab paper` (api/openapi.yaml, schema PaperReport): formats the Findings
// (sweep/paper_findings.hpp) and computes nothing; its "markdown" is the Markdown writer's text.
#include <cmath>

#include "api/version.hpp"
#include "sweep/paper.hpp"
#include "sweep/paper_findings.hpp"

namespace eelab::sweep::paper {

using namespace report;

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

nlohmann::json entry_json(const std::array<double, 4>& v) {
  return {{"max_es_j", number_or_null(v[0])},
          {"min_es_j", number_or_null(v[1])},
          {"max_cot", number_or_null(v[2])},
          {"min_cot", number_or_null(v[3])}};
}

}  // namespace

nlohmann::json report_json(const Findings& f) {
  using nlohmann::json;
  const Data& d = f.d;
  const Outcome& o = d.o;
  const Grids& g = o.grids;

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
              {"factor_at_min_tau", number_or_null(f.rov.factor_lo)},
              {"factor_at_max_tau", number_or_null(f.rov.factor_hi)},
              {"min_cot_physical", number_or_null(f.rov.min_cot_physical)}};

  json tables = json::array();
  for (const SnakeTable& table : f.tables.tables)
    for (const TableLine& line : table.lines)
      tables.push_back({{"table", table.number},
                        {"pattern", table.pattern},
                        {"links", line.n},
                        {"subfigure", line.sf->id},
                        {"figure", line.figure},
                        {"paper", entry_json(line.paper_values)},
                        {"eelab", line.has_runs ? entry_json(line.ours) : json(nullptr)}});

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
                          {"pass", f.verdict(c.key)}});

  const auto& abs_rel = f.tables.abs_rel;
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
           {{"entries", abs_rel.size()},
            {"median_abs_rel", abs_rel.empty() ? json(nullptr) : json(f.tables.median_abs_rel)}}},
          {"snake_runs", snake_runs},
          {"claims", claim_list},
          {"markdown", report_markdown(f)}};
}

nlohmann::json report_json(const Outcome& o) { return report_json(Findings(o)); }

}  // namespace eelab::sweep::paper
