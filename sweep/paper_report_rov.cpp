// The ROV section of the paper report: its findings on the paper's and the fine grid.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "sweep/paper_report_parts.hpp"
#include "sweep/stats.hpp"

namespace eelab::sweep::paper::report {
// ---------------------------------------------------------------- ROV

RovFindings rov_findings(const Data& d) {
  RovFindings f;
  const Grids& g = d.o.grids;
  auto e = [](const Run& r) { return r.e(); };
  if (!d.rov_paper.empty()) {
    f.emin = arg_best(d.rov_paper, e, false);
    f.emax = arg_best(d.rov_paper, e, true);
    f.lo = &d.rov_paper.front();
    f.hi = &d.rov_paper.back();
    f.factor_lo = g.rov_energy_min_j / f.lo->e();
    f.factor_hi = g.rov_energy_max_j / f.hi->e();
    f.ratio_ours = f.hi->e() / f.lo->e();
    f.ratio_paper = g.rov_energy_max_j / g.rov_energy_min_j;
  }
  if (!d.rov_fine.empty()) {
    f.fine_emin = arg_best(d.rov_fine, e, false);
    f.fine_emax = arg_best(d.rov_fine, e, true);
  }
  for (const auto* set : {&d.rov_paper, &d.rov_fine})
    for (const Run& r : *set)
      if (!(r.cot() >= f.min_cot_physical)) f.min_cot_physical = r.cot();
  return f;
}

void rov_section(std::ostream& md, const Data& d, const RovFindings& f) {
  const Grids& g = d.o.grids;
  md << "## ROV (Fig. 2, sect. 5.3)\n\n";
  md << "Set-up: the reading of model-notes §2 (ν(0) = [0, 0, −2, 0, 0, 0], η(0) = 0, stop when the vehicle has "
        "**risen** 4 m, located as an event), τ = [τx, 0, 0, 0, 0, 0]. Energy E = ∫ τ·ν dt, COT = E / (m g d), "
        "m = 3184 kg, g = 9.81, d = 4 m. eelab reports the physical energy integral.\n\n";
  md << "### The paper's grid: τx = " << range_text(g.rov_paper_range) << " N (inferred)\n\n";
  if (!g.rov_paper_note.empty()) md << "*" << g.rov_paper_note << "*\n\n";
  md << "| τx [N] | time to the 4 m rise [s] | max surge velocity [m/s] | energy [J] | COT "
        "|\n|---:|---:|---:|---:|---:|\n";
  for (const Run& r : d.rov_paper)
    md << "| " << num(r.info->tau_x_n, 6) << " | " << fixed(r.time(), 3) << " | " << fixed(r.surge(), 4) << " | "
       << num(r.e(), 6) << " | " << num(r.cot(), 5) << " |\n";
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
  std::vector<std::string> drops;
  double worst = 0;
  std::string worst_text;
  for (std::size_t i = 1; i < d.rov_fine.size(); ++i) {
    const Run &a = d.rov_fine[i - 1], &b = d.rov_fine[i];
    if (b.e() < a.e()) {
      drops.push_back(num(a.info->tau_x_n, 6) + " → " + num(b.info->tau_x_n, 6) + " N");
      if (a.e() - b.e() > worst) {
        worst = a.e() - b.e();
        worst_text = num(a.e(), 5) + " J at " + num(a.info->tau_x_n, 6) + " N to " + num(b.e(), 5) + " J at " +
                     num(b.info->tau_x_n, 6) + " N (time to the rise " + fixed(a.time(), 2) + " s → " +
                     fixed(b.time(), 2) + " s)";
      }
    }
  }
  if (drops.empty()) {
    md << "- energy increases monotonically with τx on this grid\n\n";
  } else {
    md << "- energy is **not monotonic** in τx: it falls at " << drops.size() << " of " << d.rov_fine.size() - 1
       << " steps (";
    for (std::size_t i = 0; i < drops.size(); ++i) md << (i ? ", " : "") << drops[i];
    md << "); the largest fall is from " << worst_text
       << ". Above that thrust the 4 m rise happens during the first pitch-over; below it, after more tumbling.\n\n";
  }
  // Which evenly stepped sub-grids of the fine grid put the extremes where the paper has them.
  const double lo = d.rov_fine.front().info->tau_x_n, hi = d.rov_fine.back().info->tau_x_n;
  std::vector<std::string> consistent, inconsistent;
  for (std::size_t stride = 1; stride < d.rov_fine.size(); ++stride) {
    if ((d.rov_fine.size() - 1) % stride) continue;
    const Run *mn = nullptr, *mx = nullptr;
    for (std::size_t i = 0; i < d.rov_fine.size(); i += stride) {
      const Run& r = d.rov_fine[i];
      if (!mn || r.e() < mn->e()) mn = &r;
      if (!mx || r.e() > mx->e()) mx = &r;
    }
    const double step = d.rov_fine[stride].info->tau_x_n - lo;
    (mn->info->tau_x_n == lo && mx->info->tau_x_n == hi ? consistent : inconsistent).push_back(num(step, 6));
  }
  md << "Evenly stepped grids from " << num(lo, 6) << " to " << num(hi, 6)
     << " N (sub-grids of the fine grid) with the minimum energy at " << num(lo, 6) << " N and the maximum at "
     << num(hi, 6) << " N, as in the paper: step ";
  for (std::size_t i = 0; i < consistent.size(); ++i) md << (i ? ", " : "") << consistent[i];
  if (consistent.empty()) md << "none";
  md << " N; not consistent: ";
  for (std::size_t i = 0; i < inconsistent.size(); ++i) md << (i ? ", " : "") << inconsistent[i];
  if (inconsistent.empty()) md << "none";
  md << " N.\n\n";
  md << "<details><summary>All fine-grid runs</summary>\n\n";
  md << "| τx [N] | time to the 4 m rise [s] | max surge velocity [m/s] | energy [J] | COT "
        "|\n|---:|---:|---:|---:|---:|\n";
  for (const Run& r : d.rov_fine)
    md << "| " << num(r.info->tau_x_n, 6) << " | " << fixed(r.time(), 3) << " | " << fixed(r.surge(), 4) << " | "
       << num(r.e(), 6) << " | " << num(r.cot(), 5) << " |\n";
  md << "\n</details>\n\n";
}

}  // namespace eelab::sweep::paper::report
