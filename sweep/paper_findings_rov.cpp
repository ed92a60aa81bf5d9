// The ROV findings of the paper report (Fig. 2): extremes on the paper's and the fine grid, the
// paper/physical factor, where the fine grid's energy falls, which sub-grids match the paper.
#include "sweep/paper_findings.hpp"

namespace eelab::sweep::paper::report {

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
  for (const auto* set : {&d.rov_paper, &d.rov_fine})
    for (const Run& r : *set)
      if (!(r.cot() >= f.min_cot_physical)) f.min_cot_physical = r.cot();
  if (d.rov_fine.empty()) return f;

  f.fine_emin = arg_best(d.rov_fine, e, false);
  f.fine_emax = arg_best(d.rov_fine, e, true);
  double worst = 0;
  for (std::size_t i = 1; i < d.rov_fine.size(); ++i) {
    const Run &a = d.rov_fine[i - 1], &b = d.rov_fine[i];
    if (b.e() < a.e()) {
      f.fine_drops.emplace_back(&a, &b);
      if (a.e() - b.e() > worst) {
        worst = a.e() - b.e();
        f.worst_drop = f.fine_drops.size() - 1;
      }
    }
  }
  f.fine_lo = d.rov_fine.front().info->tau_x_n;
  f.fine_hi = d.rov_fine.back().info->tau_x_n;
  for (std::size_t stride = 1; stride < d.rov_fine.size(); ++stride) {
    if ((d.rov_fine.size() - 1) % stride) continue;
    const Run *mn = nullptr, *mx = nullptr;
    for (std::size_t i = 0; i < d.rov_fine.size(); i += stride) {
      const Run& r = d.rov_fine[i];
      if (!mn || r.e() < mn->e()) mn = &r;
      if (!mx || r.e() > mx->e()) mx = &r;
    }
    const double step = d.rov_fine[stride].info->tau_x_n - f.fine_lo;
    (mn->info->tau_x_n == f.fine_lo && mx->info->tau_x_n == f.fine_hi ? f.consistent_steps : f.inconsistent_steps)
        .push_back(step);
  }
  return f;
}

}  // namespace eelab::sweep::paper::report
