// The Markdown report of `eelab paper`: formats the Findings (sweep/paper_findings.hpp) and
// computes nothing. This file: the run, the ROV, the snake tables, the summary and the files;
// the claims are in paper_report_markdown_claims.cpp.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "api/version.hpp"
#include "sweep/paper.hpp"
#include "sweep/paper_findings.hpp"
#include "sweep/progress_text.hpp"

namespace eelab::sweep::paper {

using namespace report;

namespace {

void run_section(std::ostream& md, const Data& d) {
  const Outcome& o = d.o;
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
}

void rov_table(std::ostream& md, const std::vector<Run>& runs) {
  md << "| τx [N] | time to the 4 m rise [s] | max surge velocity [m/s] | energy [J] | COT "
        "|\n|---:|---:|---:|---:|---:|\n";
  for (const Run& r : runs)
    md << "| " << num(r.info->tau_x_n, 6) << " | " << fixed(r.time(), 3) << " | " << fixed(r.surge(), 4) << " | "
       << num(r.e(), 6) << " | " << num(r.cot(), 5) << " |\n";
}

void step_list(std::ostream& md, const std::vector<double>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i) md << (i ? ", " : "") << num(steps[i], 6);
  if (steps.empty()) md << "none";
}

void rov_section(std::ostream& md, const Data& d, const RovFindings& f) {
  const Grids& g = d.o.grids;
  md << "## ROV (Fig. 2, sect. 5.3)\n\n";
  md << "Set-up: the reading of model-notes §2 (ν(0) = [0, 0, −2, 0, 0, 0], η(0) = 0, stop when the vehicle has "
        "**risen** 4 m, located as an event), τ = [τx, 0, 0, 0, 0, 0]. Energy E = ∫ τ·ν dt, COT = E / (m g d), "
        "m = 3184 kg, g = 9.81, d = 4 m. eelab reports the physical energy integral.\n\n";
  md << "### The paper's grid: τx = " << range_text(g.rov_paper_range) << " N (inferred)\n\n";
  if (!g.rov_paper_note.empty()) md << "*" << g.rov_paper_note << "*\n\n";
  rov_table(md, d.rov_paper);
  md << "\n";
  if (!f.emin) {
    md << "No completed ROV run on the paper's grid.\n\n";
    return;
  }
  md << "### Against the paper's printed values\n\n";
  md << "| quantity | paper (printed) | eelab (physical) | paper / eelab |\n|---|---:|---:|---:|\n";
  md << "| min energy [J] | " << num(g.rov_energy_min_j) << " | " << num(f.emin->e(), 6)
     << " (τx = " << num(f.emin->info->tau_x_n, 6) << " N) | " << fixed(g.rov_energy_min_j / f.emin->e(), 2) << " |\n";
  md << "| max energy [J] | " << num(g.rov_energy_max_j) << " | " << num(f.emax->e(), 6)
     << " (τx = " << num(f.emax->info->tau_x_n, 6) << " N) | " << fixed(g.rov_energy_max_j / f.emax->e(), 2) << " |\n";
  md << "| min COT | " << num(g.rov_cot_min) << " | " << num(f.emin->cot(), 5) << " | "
     << fixed(g.rov_cot_min / f.emin->cot(), 2) << " |\n";
  md << "| max COT | " << num(g.rov_cot_max) << " | " << num(f.emax->cot(), 5) << " | "
     << fixed(g.rov_cot_max / f.emax->cot(), 2) << " |\n";
  md << "| E(" << num(f.hi->info->tau_x_n, 6) << " N) / E(" << num(f.lo->info->tau_x_n, 6) << " N) | "
     << fixed(f.ratio_paper, 4) << " (max/min) | " << fixed(f.ratio_ours, 4) << " | "
     << fixed(f.ratio_paper / f.ratio_ours, 4) << " |\n\n";
  md << "**The paper/physical factor** is " << fixed(f.factor_lo, 3) << " at τx = " << num(f.lo->info->tau_x_n, 6)
     << " N and " << fixed(f.factor_hi, 3) << " at τx = " << num(f.hi->info->tau_x_n, 6)
     << " N (the paper's printed minimum and maximum divided by eelab's energy at the ends of the range). "
        "The ratio E(max τx)/E(min τx) differs from the paper's by ";
  {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.3f %%", 100.0 * (f.ratio_ours / f.ratio_paper - 1.0));
    md << buf;
  }
  if (std::abs(f.factor_lo / f.factor_hi - 1.0) < 0.01)
    md << ", so the shape is reproduced while the paper's absolute values are a constant factor of "
       << fixed(0.5 * (f.factor_lo + f.factor_hi), 2)
       << " larger — consistent with power samples at 40 Hz summed without Δt (model-notes §2).";
  else md << "; the factors at the two ends differ by more than 1 %, so no single scale explains the difference.";
  md << " eelab does not apply any factor; the claims below are judged against both the printed and the physical "
        "values.\n\n";
  if (g.rov_source.size()) md << "Printed values: " << g.rov_source << ".\n\n";

  md << "### Fine grid: τx = " << range_text(d.o.quick ? g.quick_rov_fine_range : g.rov_fine_range) << " N\n\n";
  if (!f.fine_emin) {
    md << "No completed ROV run on the fine grid.\n\n";
    return;
  }
  md << "- minimum energy " << num(f.fine_emin->e(), 6) << " J (COT " << num(f.fine_emin->cot(), 4)
     << ") at τx = " << num(f.fine_emin->info->tau_x_n, 6) << " N\n";
  md << "- maximum energy " << num(f.fine_emax->e(), 6) << " J (COT " << num(f.fine_emax->cot(), 4)
     << ") at τx = " << num(f.fine_emax->info->tau_x_n, 6) << " N\n";
  if (f.fine_drops.empty()) {
    md << "- energy increases monotonically with τx on this grid\n\n";
  } else {
    md << "- energy is **not monotonic** in τx: it falls at " << f.fine_drops.size() << " of " << d.rov_fine.size() - 1
       << " steps (";
    for (std::size_t i = 0; i < f.fine_drops.size(); ++i)
      md << (i ? ", " : "") << num(f.fine_drops[i].first->info->tau_x_n, 6) << " → "
         << num(f.fine_drops[i].second->info->tau_x_n, 6) << " N";
    const Run &a = *f.fine_drops[f.worst_drop].first, &b = *f.fine_drops[f.worst_drop].second;
    md << "); the largest fall is from " << num(a.e(), 5) << " J at " << num(a.info->tau_x_n, 6) << " N to "
       << num(b.e(), 5) << " J at " << num(b.info->tau_x_n, 6) << " N (time to the rise " << fixed(a.time(), 2)
       << " s → " << fixed(b.time(), 2) << " s)"
       << ". Above that thrust the 4 m rise happens during the first pitch-over; below it, after more tumbling.\n\n";
  }
  md << "Evenly stepped grids from " << num(f.fine_lo, 6) << " to " << num(f.fine_hi, 6)
     << " N (sub-grids of the fine grid) with the minimum energy at " << num(f.fine_lo, 6) << " N and the maximum at "
     << num(f.fine_hi, 6) << " N, as in the paper: step ";
  step_list(md, f.consistent_steps);
  md << " N; not consistent: ";
  step_list(md, f.inconsistent_steps);
  md << " N.\n\n";
  md << "<details><summary>All fine-grid runs</summary>\n\n";
  rov_table(md, d.rov_fine);
  md << "\n</details>\n\n";
}

void snake_tables(std::ostream& md, const Data& d, const TableFindings& tf) {
  const Grids& g = d.o.grids;
  md << "## Snake robot (Figs. 3-6, Tables 2-3)\n\n";
  md << "**The grids are inferred, not the paper's.** The paper does not print the gait grids of Figs. 3-6. ";
  if (!g.snake_grid_note.empty()) md << g.snake_grid_note << " ";
  md << "Exact agreement therefore cannot be expected; the comparison shows how close these grids come.\n\n";
  md << "Grids used (each free axis evenly spaced, ends included" << (d.o.quick ? "; **quick mode**" : "") << "):\n\n";
  md << "| sub-figure | fixed | free axes | runs per (n, pattern) |\n|---|---|---|---:|\n";
  for (const GridLine& line : tf.grids) {
    std::string fixed_text;
    for (const auto& [path, v] : line.sf->fixed.items())
      fixed_text += (fixed_text.empty() ? "" : ", ") + path + " = " +
                    (v.is_object() ? "360°·" + num(v["body_waves"].get<double>(), 3) + "/(n−1)" : cell_text(v));
    std::string axes_text;
    for (const GridAxis& a : line.axes) {
      std::string list;
      for (double v : a.values) list += (list.empty() ? "" : ", ") + num(v, 5);
      axes_text += (axes_text.empty() ? "" : "; ") + a.path + " ∈ {" + list + "}";
    }
    md << "| (" << line.sf->id << ") | " << fixed_text << " | " << axes_text << " | " << line.runs << " |\n";
  }
  md << "\nEs = ∫ Σ uᵢ φ̇ᵢ dt over the run to 4 m (signed), COT = Es / (n m g d). Δ = (eelab − paper) / paper.\n\n";

  for (const SnakeTable& table : tf.tables) {
    md << "### Table " << table.number << " — "
       << (table.pattern == "lateral" ? "lateral undulation" : "eel-like motion") << "\n\n";
    md << "| n | fig. | max Es paper | max Es eelab | Δ | min Es paper | min Es eelab | Δ | max COT paper | max COT "
          "eelab | Δ | "
          "min COT paper | min COT eelab | Δ "
          "|\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const TableLine& line : table.lines) {
      md << "| " << line.n << " | " << line.figure << " |";
      for (int k = 0; k < 4; ++k) {
        if (line.has_runs)
          md << " " << num(line.paper_values[k]) << " | " << num(line.ours[k]) << " | " << pct(line.rel[k]) << " |";
        else md << " " << num(line.paper_values[k]) << " | — | — |";
      }
      md << "\n";
    }
    md << "\n";
  }
  if (!tf.abs_rel.empty()) {
    const std::size_t n = tf.abs_rel.size();
    md << "**Agreement with Tables 2-3** (" << n << " entries): median |Δ| = " << pct(tf.median_abs_rel).substr(1)
       << "; " << tf.within_15 << " of " << n << " within 15 %, " << tf.within_40 << " within 40 %, " << tf.within_100
       << " within 100 %. Median |Δ| by quantity: ";
    bool first = true;
    for (const auto& [q, m] : tf.median_by_quantity) {
      md << (first ? "" : ", ") << q << " " << pct(m).substr(1);
      first = false;
    }
    md << ". Largest difference: ";
    if (const auto& w = tf.worst)
      md << w->quantity << ", " << w->pattern << ", n = " << w->n << ", (" << w->sub << "): paper " << num(w->paper)
         << ", eelab " << num(w->ours) << " (" << pct(w->rel) << "), at " << gait_text(w->run) << ", "
         << fixed(w->run.time(), 1) << " s to 4 m at " << num(w->run.speed(), 3) << " m/s";
    md << ".\n\n";
  }
  if (!g.tables_source.empty()) md << "Paper values: " << g.tables_source << ".\n\n";

  if (!tf.slow.empty()) {
    md << "**Gaits that barely advance** (time to 4 m above 5 × the median of their sub-figure: the gait makes "
          "almost no net progress, so it works for a long time before it is 4 m from its start, and it sets the "
          "maximum Es of its sub-figure):\n\n";
    for (const SlowGait& s : tf.slow)
      md << "- " << s.pattern << ", n = " << s.n << ", (" << s.sub << "), " << gait_text(s.run) << ": "
         << fixed(s.run.time(), 1) << " s to 4 m (sub-figure median " << fixed(s.median_time, 1) << " s), Es "
         << num(s.run.e(), 5) << " J, COT " << num(s.run.cot(), 4) << ", energy-balance residual "
         << num(s.run.row->result->audit.residual, 2) << "\n";
    md << "\nA small energy-balance residual (actuator work against the change of kinetic energy plus the "
          "dissipated energy, relative to ∫|P| dt) says the run is numerically consistent; such a gait is a feature "
          "of the model's response, and a grid point near one changes a table maximum by orders of magnitude — one "
          "reason the inferred grids cannot match every entry.\n\n";
  }
}

}  // namespace

std::string report_markdown(const Findings& f) {
  std::ostringstream md;
  const Outcome& o = f.d.o;
  run_section(md, f.d);
  rov_section(md, f.d, f.rov);
  snake_tables(md, f.d, f.tables);
  report::claims_markdown(md, f);

  md << "## Summary of verdicts\n\n| claim | verdict |\n|---|---|\n";
  for (const ClaimLine& c : kClaimLines)
    md << "| " << c.text << (c.against ? std::string(" — ") + c.against + " ROV values" : "") << " | "
       << verdict(f.verdict(c.key)) << " |\n";
  md << "\n";

  md << "## Files\n\n";
  md << "- `" << study_file(Study::rov_paper_grid) << "`, `" << study_file(Study::rov_fine_grid)
     << "`: one row per ROV run\n";
  for (const std::string& p : o.grids.patterns)
    md << "- `" << study_file(Study::snake, p) << "`: one row per snake run (" << p << ")\n";
  md << "\nColumns as for `eelab sweep` (docs/sweeps.md); max_forward_speed_m_s is the ROV's surge velocity u and the "
        "snake's forward velocity v̄ₜ. Each row's request_hash identifies its complete run request.\n";
  return md.str();
}

std::string report_markdown(const Outcome& o) { return report_markdown(Findings(o)); }

}  // namespace eelab::sweep::paper
