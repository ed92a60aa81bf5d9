// The paper's claims (1) to (5), each judged on this run's rows.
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
// ---------------------------------------------------------------- claims

void claims(std::ostream& md, const Data& d, const RovFindings& rf, ClaimVerdicts& cv) {
  const Grids& g = d.o.grids;
  md << "## The paper's claims, checked on this run\n\n";
  md << "Only runs that reached 4 m enter (" << d.snake.size() << " snake, " << d.rov_paper.size() + d.rov_fine.size()
     << " ROV; " << d.not_completed_snake << " snake and " << d.not_completed_rov << " ROV runs did not).\n\n";

  // (1) eel vs lateral, paired at the same (n, sub-figure, grid cell): same n means same mass, so
  // comparing COT is comparing Es.
  {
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
    bool pass = true, judged = false, table_pass = true, paper_table_pass = true;
    const bool both = std::count(g.patterns.begin(), g.patterns.end(), "eel") &&
                      std::count(g.patterns.begin(), g.patterns.end(), "lateral");
    for (int n : g.links) {
      std::size_t wins = 0, total = 0;
      std::vector<double> ratios;
      std::map<std::string, std::pair<std::size_t, std::size_t>> per_sub;
      std::size_t paper_wins = 0, paper_total = 0, our_wins = 0, our_total = 0;
      for (const Subfigure& sf : g.subfigures) {
        for (std::size_t c = 0; both && c < d.cells(sf.id); ++c) {
          const Run* e = d.cell("eel", n, sf.id, c);
          const Run* l = d.cell("lateral", n, sf.id, c);
          if (!e || !l) continue;
          ++total;
          ++per_sub[sf.id].second;
          ratios.push_back(e->cot() / l->cot());
          if (e->cot() < l->cot()) {
            ++wins;
            ++per_sub[sf.id].first;
          }
        }
        if (both) {
          const TableEntry &pe = g.tables.at("eel").at(n).at(sf.id), &pl = g.tables.at("lateral").at(n).at(sf.id);
          paper_wins += (pe.max_es_j < pl.max_es_j) + (pe.min_es_j < pl.min_es_j);
          paper_total += 2;
          const auto ge = d.group("eel", n, sf.id), gl = d.group("lateral", n, sf.id);
          if (!ge.empty() && !gl.empty()) {
            auto e = [](const Run& r) { return r.e(); };
            our_wins += (arg_best(ge, e, true)->e() < arg_best(gl, e, true)->e()) +
                        (arg_best(ge, e, false)->e() < arg_best(gl, e, false)->e());
            our_total += 2;
          }
        }
      }
      const double frac = total ? static_cast<double>(wins) / static_cast<double>(total) : kNaN;
      md << "| " << n << " | " << wins << "/" << total << " (" << fixed(100 * frac, 0) << " %) |";
      for (const Subfigure& sf : g.subfigures) {
        const auto& ps = per_sub[sf.id];
        md << " " << ps.first << "/" << ps.second << " |";
      }
      md << " " << fixed(median(ratios), 3) << " | " << our_wins << "/" << our_total << " | " << paper_wins << "/"
         << paper_total << " |\n";
      if (our_total && n > 10) table_pass = table_pass && 2 * our_wins > our_total;
      if (our_total && n < 10) table_pass = table_pass && 2 * our_wins < our_total;
      if (paper_total && n > 10) paper_table_pass = paper_table_pass && 2 * paper_wins > paper_total;
      if (paper_total && n < 10) paper_table_pass = paper_table_pass && 2 * paper_wins < paper_total;
      if (total && n > 10) {
        judged = true;
        pass = pass && frac > 0.5;
      }
      if (total && n < 10) {
        judged = true;
        pass = pass && frac < 0.5;
      }
    }
    pass = pass && judged;
    cv.v["1"] = pass;
    md << "\nVerdict: " << verdict(pass) << (judged ? "" : " (no n above or below 10 with both patterns)")
       << ". (n = 10 is outside the claim and shown for information.)\n\n";
    md << "For comparison, the table-style reading the paper used (the 2 × " << g.subfigures.size()
       << " max and min Es of Tables 2-3 per n; eel-like lower in more than half for n > 10, in fewer than half for "
          "n < 10) gives "
       << (table_pass ? "PASS" : "FAIL") << " on eelab's extremes and " << (paper_table_pass ? "PASS" : "FAIL")
       << " on the paper's own tables. It compares 6 extreme values, not the gaits, so the verdict above is the "
          "one recorded.\n\n";
  }

  // (2) Es and COT grow with n, pointwise.
  {
    md << "### (2) Energy and COT grow with the number of links\n\n";
    md << "Test: at every grid point (same pattern, sub-figure and grid position) check Es(n) and COT(n) increase "
          "strictly over n = ";
    for (std::size_t i = 0; i < g.links.size(); ++i) md << (i ? ", " : "") << g.links[i];
    md << ". (Sub-figure (a) has δ = 360°/(n−1), so there the gait changes with n as the paper's does.) PASS when "
          "both hold at every point.\n\n";
    md << "| pattern | fig. | Es grows | COT grows | paper's Tables: max/min Es grow | max/min COT grow "
          "|\n|---|---|---:|---:|---|---|\n";
    std::size_t e_ok = 0, c_ok = 0, total = 0;
    std::vector<std::string> energy_breaks;
    std::vector<int> links = g.links;
    std::sort(links.begin(), links.end());
    for (const std::string& pattern : g.patterns) {
      for (const Subfigure& sf : g.subfigures) {
        std::size_t eo = 0, co = 0, t = 0;
        for (std::size_t c = 0; c < d.cells(sf.id); ++c) {
          std::vector<const Run*> seq;
          for (int n : links) seq.push_back(d.cell(pattern, n, sf.id, c));
          if (std::count(seq.begin(), seq.end(), nullptr)) continue;
          ++t;
          bool ge = true, gc = true;
          for (std::size_t k = 1; k < seq.size(); ++k) {
            ge = ge && seq[k]->e() > seq[k - 1]->e();
            gc = gc && seq[k]->cot() > seq[k - 1]->cot();
          }
          if (!ge) {
            std::string t2 = pattern + ", (" + sf.id + "), " + gait_text(*seq.back()) + ": Es";
            for (const Run* r : seq) t2 += " " + num(r->e(), 4) + " (n = " + std::to_string(r->info->links) + ")";
            energy_breaks.push_back(t2);
          }
          eo += ge;
          co += gc;
        }
        e_ok += eo;
        c_ok += co;
        total += t;
        auto grows = [&](auto field) {
          bool ok = true;
          for (std::size_t k = 1; k < links.size(); ++k)
            ok = ok && field(g.tables.at(pattern).at(links[k]).at(sf.id)) >
                           field(g.tables.at(pattern).at(links[k - 1]).at(sf.id));
          return ok ? "yes" : "no";
        };
        md << "| " << pattern << " | (" << sf.id << ") | " << eo << "/" << t << " | " << co << "/" << t << " | "
           << grows([](const TableEntry& e) { return e.max_es_j; }) << " / "
           << grows([](const TableEntry& e) { return e.min_es_j; }) << " | "
           << grows([](const TableEntry& e) { return e.max_cot; }) << " / "
           << grows([](const TableEntry& e) { return e.min_cot; }) << " |\n";
      }
    }
    const bool pe = total && e_ok == total, pc = total && c_ok == total;
    cv.v["2"] = pe && pc;
    cv.v["2 energy"] = pe;
    cv.v["2 cot"] = pc;
    md << "\nEs grows at " << e_ok << "/" << total << " points (" << verdict(pe) << "), COT at " << c_ok << "/" << total
       << " (" << verdict(pc) << "). Verdict: " << verdict(pe && pc) << ".";
    if (!energy_breaks.empty()) {
      md << " Where Es does not grow: ";
      for (std::size_t i = 0; i < energy_breaks.size() && i < 5; ++i) md << (i ? "; " : "") << energy_breaks[i];
      if (energy_breaks.size() > 5) md << "; ...";
      md << ".";
    }
    md << " COT = Es / (n m g d) divides by the mass n m, so it grows with n only where Es grows faster than n "
          "(compare the paper's own columns at the right).\n\n";
  }

  // Snake extremes for (3) and (5).
  const Run* cot_max = arg_best(
      d.snake, [](const Run& r) { return r.cot(); }, true);
  const Run* e_max = arg_best(
      d.snake, [](const Run& r) { return r.e(); }, true);
  auto where = [](const Run* r) {
    return r ? std::string(r->info->pattern) + ", n = " + std::to_string(r->info->links) + ", (" + r->info->subfigure +
                   "), " + gait_text(*r)
             : std::string("—");
  };

  // (3) every snake COT below the ROV's lowest COT.
  {
    md << "### (3) Every snake gait's COT is below the ROV's lowest COT\n\n";
    const double printed = g.rov_cot_min, physical = rf.min_cot_physical;
    const bool p1 = cot_max && cot_max->cot() < printed, p2 = cot_max && cot_max->cot() < physical;
    std::size_t above = 0;
    std::map<std::string, std::size_t> above_by;
    for (const Run& r : d.snake)
      if (r.cot() >= physical) {
        ++above;
        ++above_by[r.info->pattern + " n=" + std::to_string(r.info->links) + " (" + r.info->subfigure + ")"];
      }
    md << "Highest snake COT: " << (cot_max ? num(cot_max->cot(), 5) : "—") << " (" << where(cot_max) << ").\n\n";
    md << "| ROV's lowest COT | value | verdict |\n|---|---:|---|\n";
    md << "| as printed in the paper | " << num(printed, 5) << " | " << verdict(p1) << " |\n";
    md << "| physical (eelab, both τx grids) | " << num(physical, 5) << " | " << verdict(p2) << " |\n\n";
    md << above << " of " << d.snake.size() << " snake runs have a COT at or above the ROV's physical minimum";
    if (!above_by.empty()) {
      md << ": ";
      bool first = true;
      for (const auto& [k, c] : above_by) {
        md << (first ? "" : ", ") << k << " " << c;
        first = false;
      }
    }
    md << ".\n\n";
    {
      std::vector<const Run*> over;
      double rest = kNaN;
      for (const Run& r : d.snake) {
        if (r.cot() >= printed) over.push_back(&r);
        else if (!(r.cot() <= rest)) rest = r.cot();
      }
      if (!over.empty()) {
        md << "Against the printed value the verdict rests on " << over.size() << (over.size() == 1 ? " run" : " runs")
           << " of " << d.snake.size() << ": ";
        for (std::size_t i = 0; i < over.size() && i < 5; ++i)
          md << (i ? "; " : "") << where(over[i]) << " — COT " << num(over[i]->cot(), 4) << ", "
             << fixed(over[i]->time(), 1) << " s to 4 m at " << num(over[i]->speed(), 3) << " m/s";
        if (over.size() > 5) md << "; ...";
        md << ". Every other snake run has a COT below " << num(rest, 4) << ".\n\n";
      }
      cv.printed_outliers["3"] = over.size();
      cv.rest_max_cot = rest;
    }
    cv.v["3 printed"] = p1;
    cv.v["3 physical"] = p2;
  }

  // (4) slower motion, lower COT.
  {
    md << "### (4) For both robots, slower motion gives lower COT\n\n";
    md << "Test, in each group of runs (one snake sub-figure for one n and pattern; one ROV τx grid): the run with the "
          "lowest COT is the slowest one, and Spearman's rank correlation ρ between speed and COT is positive. Speed: "
          "the snake's mean speed (4 m / time), the ROV's maximum surge velocity (Fig. 2a). PASS for a robot when "
          "every group passes; the claim needs both robots.\n\n";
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
    bool rov_pass = true, snake_pass = true, any_rov = false, any_snake = false;
    std::vector<std::string> failures;
    double rho_min_snake = 1, rho_min_rov = 1;
    std::size_t snake_groups = 0, snake_ok = 0, rov_groups = 0, rov_ok = 0;
    md << "| group | runs | ρ(speed, COT) | lowest COT at the slowest run | COT monotonic in speed "
          "|\n|---|---:|---:|---|---|\n";
    for (const G& grp : groups) {
      std::vector<double> speed, cot;
      for (const Run& r : grp.runs) {
        speed.push_back(grp.rov ? r.surge() : r.speed());
        cot.push_back(r.cot());
      }
      const double rho = spearman(speed, cot);
      const std::size_t slowest = std::min_element(speed.begin(), speed.end()) - speed.begin();
      const std::size_t cheapest = std::min_element(cot.begin(), cot.end()) - cot.begin();
      const bool at_slowest = slowest == cheapest;
      std::vector<std::size_t> order(speed.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return speed[a] < speed[b]; });
      std::size_t breaks = 0;
      for (std::size_t i = 1; i < order.size(); ++i) breaks += cot[order[i]] < cot[order[i - 1]];
      const bool ok = at_slowest && rho > 0;
      if (grp.rov) {
        any_rov = true;
        ++rov_groups;
        rov_ok += ok;
        rov_pass = rov_pass && ok;
        rho_min_rov = std::min(rho_min_rov, std::isfinite(rho) ? rho : -1.0);
      } else {
        any_snake = true;
        ++snake_groups;
        snake_ok += ok;
        snake_pass = snake_pass && ok;
        rho_min_snake = std::min(rho_min_snake, std::isfinite(rho) ? rho : -1.0);
      }
      if (!ok) failures.push_back(grp.name);
      md << "| " << grp.name << " | " << grp.runs.size() << " | " << fixed(rho, 3) << " | "
         << (at_slowest ? "yes" : "no") << " | "
         << (breaks ? "no (" + std::to_string(breaks) + " falls)" : std::string("yes")) << " |\n";
    }
    rov_pass = rov_pass && any_rov;
    snake_pass = snake_pass && any_snake;
    md << "\nROV: " << rov_ok << "/" << rov_groups << " groups pass, lowest ρ " << fixed(rho_min_rov, 3) << " — "
       << verdict(rov_pass) << ". Snake: " << snake_ok << "/" << snake_groups << " groups pass, lowest ρ "
       << fixed(rho_min_snake, 3) << " — " << verdict(snake_pass) << ". Verdict: " << verdict(rov_pass && snake_pass)
       << ".";
    if (!failures.empty()) {
      md << " Failing groups: ";
      for (std::size_t i = 0; i < failures.size(); ++i) md << (i ? "; " : "") << failures[i];
      md << ".";
    }
    md << "\n\n";
    cv.v["4"] = rov_pass && snake_pass;
  }

  // (5) every snake run uses less energy than the ROV.
  {
    md << "### (5) Every snake run uses less total energy over 4 m than the ROV\n\n";
    const double printed = g.rov_energy_min_j;
    const double physical = std::min(rf.emin ? rf.emin->e() : kNaN, rf.fine_emin ? rf.fine_emin->e() : kNaN);
    const bool p1 = e_max && e_max->e() < printed, p2 = e_max && e_max->e() < physical;
    md << "Highest snake energy: " << (e_max ? num(e_max->e(), 5) : "—") << " J (" << where(e_max) << ").\n\n";
    md << "| ROV's lowest energy | value [J] | verdict |\n|---|---:|---|\n";
    md << "| as printed in the paper | " << num(printed, 5) << " | " << verdict(p1) << " |\n";
    md << "| physical (eelab, both τx grids) | " << num(physical, 5) << " | " << verdict(p2) << " |\n\n";
    if (e_max && std::isfinite(physical))
      md << "Even against the physical value the margin is a factor of " << fixed(physical / e_max->e(), 1) << ".\n\n";
    cv.v["5 printed"] = p1;
    cv.v["5 physical"] = p2;
  }

  // Which verdict changes.
  md << "### What changes with the ROV's reading\n\n";
  for (const char* c : {"3", "5"}) {
    const bool a = cv.v[std::string(c) + " printed"], b = cv.v[std::string(c) + " physical"];
    md << "- Claim (" << c << "): " << (a ? "PASS" : "FAIL") << " against the printed ROV values, "
       << (b ? "PASS" : "FAIL") << " against the physical ones — ";
    if (a != b)
      md << "**the verdict changes.** The paper's conclusion rests on ROV energies about " << fixed(rf.factor_lo, 0)
         << " times the physical integral; with the physical values the claim " << (b ? "holds" : "does not hold")
         << ".\n";
    else md << "the verdict does not change";
    if (a == b && std::string(c) == "3" && !a && cv.printed_outliers["3"] > 0 && cv.rest_max_cot < g.rov_cot_min &&
        cv.rest_max_cot >= rf.min_cot_physical) {
      md << " on this grid, but only because of the " << cv.printed_outliers["3"]
         << (cv.printed_outliers["3"] == 1 ? " run" : " runs") << " listed under (3). Without "
         << (cv.printed_outliers["3"] == 1 ? "it" : "them") << " the highest snake COT is " << num(cv.rest_max_cot, 4)
         << ": below the printed ROV minimum " << num(g.rov_cot_min, 5) << " (PASS) and above the physical one, "
         << num(rf.min_cot_physical, 4)
         << " (FAIL). For every other gait, **the verdict changes from PASS to FAIL** once the ROV's energy is the "
            "physical integral: the paper's conclusion that the snake robots have the lower COT rests on ROV "
            "energies about "
         << fixed(rf.factor_lo, 0) << " times too large.\n";
    } else if (a == b) {
      md << ".\n";
    }
  }
  md << "\n";
}

}  // namespace eelab::sweep::paper::report
