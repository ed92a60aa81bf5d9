// The paper's claims (3) to (5), each judged on this run's rows, what changes with the ROV's
// reading, and the Findings that gathers every section (claims 1-2: paper_findings_snake.cpp).
#include <algorithm>
#include <cmath>

#include "sweep/paper_findings.hpp"
#include "sweep/stats.hpp"

namespace eelab::sweep::paper::report {

Claim3 claim3(const Data& d, const RovFindings& rf) {
  Claim3 c;
  c.cot_max = arg_best(
      d.snake, [](const Run& r) { return r.cot(); }, true);
  c.printed = d.o.grids.rov_cot_min;
  c.physical = rf.min_cot_physical;
  c.pass_printed = c.cot_max && c.cot_max->cot() < c.printed;
  c.pass_physical = c.cot_max && c.cot_max->cot() < c.physical;
  for (const Run& r : d.snake)
    if (r.cot() >= c.physical) {
      ++c.above;
      ++c.above_by[r.info->pattern + " n=" + std::to_string(r.info->links) + " (" + r.info->subfigure + ")"];
    }
  for (const Run& r : d.snake) {
    if (r.cot() >= c.printed) c.over_printed.push_back(&r);
    else if (!(r.cot() <= c.rest_max_cot)) c.rest_max_cot = r.cot();
  }
  return c;
}

Claim4 claim4(const Data& d) {
  const Grids& g = d.o.grids;
  struct G {
    std::string name;
    std::vector<Run> runs;
    bool rov;
  };
  std::vector<G> groups;
  if (!d.rov_paper.empty()) groups.push_back({"ROV, paper grid", d.rov_paper, true});
  if (!d.rov_fine.empty()) groups.push_back({"ROV, fine grid", d.rov_fine, true});
  for (const std::string& pattern : g.patterns)
    for (int n : g.links)
      for (const Subfigure& sf : g.subfigures) {
        auto grp = d.group(pattern, n, sf.id);
        if (grp.size() >= 2)
          groups.push_back({pattern + ", n = " + std::to_string(n) + ", (" + sf.id + ")", grp, false});
      }
  Claim4 c;
  bool rov_pass = true, snake_pass = true, any_rov = false, any_snake = false;
  for (const G& grp : groups) {
    std::vector<double> speed, cot;
    for (const Run& r : grp.runs) {
      speed.push_back(grp.rov ? r.surge() : r.speed());
      cot.push_back(r.cot());
    }
    SpeedGroup s;
    s.name = grp.name;
    s.runs = grp.runs.size();
    s.rov = grp.rov;
    s.rho = spearman(speed, cot);
    const std::size_t slowest = std::min_element(speed.begin(), speed.end()) - speed.begin();
    const std::size_t cheapest = std::min_element(cot.begin(), cot.end()) - cot.begin();
    s.at_slowest = slowest == cheapest;
    std::vector<std::size_t> order(speed.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return speed[a] < speed[b]; });
    for (std::size_t i = 1; i < order.size(); ++i) s.falls += cot[order[i]] < cot[order[i - 1]];
    s.pass = s.at_slowest && s.rho > 0;
    const double rho_or_worst = std::isfinite(s.rho) ? s.rho : -1.0;
    if (grp.rov) {
      any_rov = true;
      ++c.rov_groups;
      c.rov_ok += s.pass;
      rov_pass = rov_pass && s.pass;
      c.rho_min_rov = std::min(c.rho_min_rov, rho_or_worst);
    } else {
      any_snake = true;
      ++c.snake_groups;
      c.snake_ok += s.pass;
      snake_pass = snake_pass && s.pass;
      c.rho_min_snake = std::min(c.rho_min_snake, rho_or_worst);
    }
    if (!s.pass) c.failures.push_back(grp.name);
    c.groups.push_back(std::move(s));
  }
  c.rov_pass = rov_pass && any_rov;
  c.snake_pass = snake_pass && any_snake;
  return c;
}

Claim5 claim5(const Data& d, const RovFindings& rf) {
  Claim5 c;
  c.e_max = arg_best(
      d.snake, [](const Run& r) { return r.e(); }, true);
  c.printed = d.o.grids.rov_energy_min_j;
  c.physical = std::min(rf.emin ? rf.emin->e() : kNaN, rf.fine_emin ? rf.fine_emin->e() : kNaN);
  c.pass_printed = c.e_max && c.e_max->e() < c.printed;
  c.pass_physical = c.e_max && c.e_max->e() < c.physical;
  return c;
}

std::vector<ReadingChange> reading_changes(const Data& d, const RovFindings& rf, const Claim3& c3, const Claim5& c5) {
  ReadingChange three{"3", c3.pass_printed, c3.pass_physical, false, c3.over_printed.size()};
  three.only_outliers = three.printed == three.physical && !three.printed && three.outliers > 0 &&
                        c3.rest_max_cot < d.o.grids.rov_cot_min && c3.rest_max_cot >= rf.min_cot_physical;
  return {three, ReadingChange{"5", c5.pass_printed, c5.pass_physical, false, 0}};
}

Findings::Findings(const Outcome& o)
    : d(o), rov(rov_findings(d)), tables(table_findings(d)), c1(claim1(d)), c2(claim2(d)), c3(claim3(d, rov)),
      c4(claim4(d)), c5(claim5(d, rov)),
      changes(reading_changes(d, rov, c3, c5)), verdicts{{"1", c1.pass},
                                                         {"2 energy", c2.energy},
                                                         {"2 cot", c2.cot},
                                                         {"3 printed", c3.pass_printed},
                                                         {"3 physical", c3.pass_physical},
                                                         {"4", c4.rov_pass && c4.snake_pass},
                                                         {"5 printed", c5.pass_printed},
                                                         {"5 physical", c5.pass_physical}} {}

}  // namespace eelab::sweep::paper::report
