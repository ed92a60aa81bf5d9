// The snake tables of the paper report (the paper's Tables 2 and 3 against this run).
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
// ---------------------------------------------------------------- snake tables

void snake_tables(std::ostream& md, const Data& d, TableStats& ts) {
  const Grids& g = d.o.grids;
  md << "## Snake robot (Figs. 3-6, Tables 2-3)\n\n";
  md << "**The grids are inferred, not the paper's.** The paper does not print the gait grids of Figs. 3-6. ";
  if (!g.snake_grid_note.empty()) md << g.snake_grid_note << " ";
  md << "Exact agreement therefore cannot be expected; the comparison shows how close these grids come.\n\n";
  md << "Grids used (each free axis evenly spaced, ends included" << (d.o.quick ? "; **quick mode**" : "") << "):\n\n";
  md << "| sub-figure | fixed | free axes | runs per (n, pattern) |\n|---|---|---|---:|\n";
  for (const Subfigure& sf : g.subfigures) {
    std::string fixed_text;
    for (const auto& [path, v] : sf.fixed.items())
      fixed_text += (fixed_text.empty() ? "" : ", ") + path + " = " +
                    (v.is_object() ? "360°·" + num(v["body_waves"].get<double>(), 3) + "/(n−1)" : cell_text(v));
    std::string axes_text;
    std::size_t runs = 0;
    for (std::size_t i = 0; i < d.o.plan.points.size(); ++i) {
      const PointInfo& info = d.o.plan.info[i];
      if (info.study == Study::snake && info.subfigure == sf.id && info.links == g.links.front() &&
          info.pattern == g.patterns.front())
        ++runs;
    }
    for (const nlohmann::json& a : sf.axes) {
      std::vector<double> vals;
      std::set<double> seen;
      for (std::size_t i = 0; i < d.o.plan.points.size(); ++i) {
        const PointInfo& info = d.o.plan.info[i];
        if (info.study != Study::snake || info.subfigure != sf.id) continue;
        const std::string path = a["path"].get<std::string>();
        const double v = path == "gait.alpha_deg"     ? info.alpha_deg
                         : path == "gait.omega_deg_s" ? info.omega_deg_s
                         : path == "gait.delta_deg"   ? info.delta_deg
                                                      : kNaN;
        if (std::isfinite(v) && seen.insert(v).second) vals.push_back(v);
      }
      std::sort(vals.begin(), vals.end());
      std::string list;
      for (double v : vals) list += (list.empty() ? "" : ", ") + num(v, 5);
      axes_text += (axes_text.empty() ? "" : "; ") + a["path"].get<std::string>() + " ∈ {" + list + "}";
    }
    md << "| (" << sf.id << ") | " << fixed_text << " | " << axes_text << " | " << runs << " |\n";
  }
  md << "\nEs = ∫ Σ uᵢ φ̇ᵢ dt over the run to 4 m (signed), COT = Es / (n m g d). Δ = (eelab − paper) / paper.\n\n";

  int table_no = 2;
  for (const std::string& pattern : g.patterns) {
    md << "### Table " << (pattern == "lateral" ? 2 : (pattern == "eel" ? 3 : table_no)) << " — "
       << (pattern == "lateral" ? "lateral undulation" : "eel-like motion") << "\n\n";
    ++table_no;
    md << "| n | fig. | max Es paper | max Es eelab | Δ | min Es paper | min Es eelab | Δ | max COT paper | max COT "
          "eelab | Δ | "
          "min COT paper | min COT eelab | Δ "
          "|\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (int n : g.links) {
      for (const Subfigure& sf : g.subfigures) {
        const auto grp = d.group(pattern, n, sf.id);
        const TableEntry& p = g.tables.at(pattern).at(n).at(sf.id);
        md << "| " << n << " | " << (pattern == "lateral" ? "3" : "5") << sf.id << "/"
           << (pattern == "lateral" ? "4" : "6") << sf.id << " |";
        if (grp.empty()) {
          md << " " << num(p.max_es_j) << " | — | — | " << num(p.min_es_j) << " | — | — | " << num(p.max_cot)
             << " | — | — | " << num(p.min_cot) << " | — | — |\n";
          continue;
        }
        const Run* ext[4] = {arg_best(
                                 grp, [](const Run& r) { return r.e(); }, true),
                             arg_best(
                                 grp, [](const Run& r) { return r.e(); }, false),
                             arg_best(
                                 grp, [](const Run& r) { return r.cot(); }, true),
                             arg_best(
                                 grp, [](const Run& r) { return r.cot(); }, false)};
        const double vals[4] = {ext[0]->e(), ext[1]->e(), ext[2]->cot(), ext[3]->cot()};
        const double paper[4] = {p.max_es_j, p.min_es_j, p.max_cot, p.min_cot};
        const char* names[4] = {"max Es", "min Es", "max COT", "min COT"};
        for (int k = 0; k < 4; ++k) {
          const double r = rel(vals[k], paper[k]);
          md << " " << num(paper[k]) << " | " << num(vals[k]) << " | " << pct(r) << " |";
          if (std::isfinite(r)) {
            ts.abs_rel.push_back(std::abs(r));
            ts.by_quantity[names[k]].push_back(std::abs(r));
            if (std::abs(r) > ts.worst) {
              ts.worst = std::abs(r);
              ts.worst_text = std::string(names[k]) + ", " + pattern + ", n = " + std::to_string(n) + ", (" + sf.id +
                              "): paper " + num(paper[k]) + ", eelab " + num(vals[k]) + " (" + pct(r) + "), at " +
                              gait_text(*ext[k]) + ", " + fixed(ext[k]->time(), 1) + " s to 4 m at " +
                              num(ext[k]->speed(), 3) + " m/s";
            }
          }
        }
        md << "\n";
      }
    }
    md << "\n";
  }
  if (!ts.abs_rel.empty()) {
    const std::size_t n = ts.abs_rel.size();
    const auto within = [&](double lim) {
      return std::count_if(ts.abs_rel.begin(), ts.abs_rel.end(), [&](double v) { return v <= lim; });
    };
    md << "**Agreement with Tables 2-3** (" << n << " entries): median |Δ| = " << pct(median(ts.abs_rel)).substr(1)
       << "; " << within(0.15) << " of " << n << " within 15 %, " << within(0.40) << " within 40 %, " << within(1.0)
       << " within 100 %. Median |Δ| by quantity: ";
    bool first = true;
    for (const char* q : {"max Es", "min Es", "max COT", "min COT"}) {
      if (!ts.by_quantity.count(q)) continue;
      md << (first ? "" : ", ") << q << " " << pct(median(ts.by_quantity[q])).substr(1);
      first = false;
    }
    md << ". Largest difference: " << ts.worst_text << ".\n\n";
  }
  if (!g.tables_source.empty()) md << "Paper values: " << g.tables_source << ".\n\n";

  // Gaits that barely advance: they dominate the maxima and are worth knowing about.
  std::vector<std::string> slow;
  for (const std::string& pattern : g.patterns)
    for (int n : g.links)
      for (const Subfigure& sf : g.subfigures) {
        const auto grp = d.group(pattern, n, sf.id);
        std::vector<double> times;
        for (const Run& r : grp) times.push_back(r.time());
        const double med = median(times);
        for (const Run& r : grp)
          if (grp.size() >= 3 && r.time() > 5 * med)
            slow.push_back(pattern + ", n = " + std::to_string(n) + ", (" + sf.id + "), " + gait_text(r) + ": " +
                           fixed(r.time(), 1) + " s to 4 m (sub-figure median " + fixed(med, 1) + " s), Es " +
                           num(r.e(), 5) + " J, COT " + num(r.cot(), 4) + ", energy-balance residual " +
                           num(r.row->result->audit.residual, 2));
      }
  if (!slow.empty()) {
    md << "**Gaits that barely advance** (time to 4 m above 5 × the median of their sub-figure: the gait makes "
          "almost no net progress, so it works for a long time before it is 4 m from its start, and it sets the "
          "maximum Es of its sub-figure):\n\n";
    for (const auto& t : slow) md << "- " << t << "\n";
    md << "\nA small energy-balance residual (actuator work against the change of kinetic energy plus the "
          "dissipated energy, relative to ∫|P| dt) says the run is numerically consistent; such a gait is a feature "
          "of the model's response, and a grid point near one changes a table maximum by orders of magnitude — one "
          "reason the inferred grids cannot match every entry.\n\n";
  }
}

}  // namespace eelab::sweep::paper::report
