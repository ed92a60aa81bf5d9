// The snake findings of the paper report: the grids used, Tables 2-3 against this run, the gaits
// that barely advance, and claims (1) (eel-like against lateral) and (2) (growth with n).
#include <algorithm>
#include <cmath>
#include <set>

#include "sweep/paper_findings.hpp"
#include "sweep/stats.hpp"

namespace eelab::sweep::paper::report {

namespace {

std::vector<GridLine> grid_lines(const Data& d) {
  const Grids& g = d.o.grids;
  std::vector<GridLine> out;
  for (const Subfigure& sf : g.subfigures) {
    GridLine line{&sf, {}, 0};
    for (std::size_t i = 0; i < d.o.plan.points.size(); ++i) {
      const PointInfo& info = d.o.plan.info[i];
      if (info.study == Study::snake && info.subfigure == sf.id && info.links == g.links.front() &&
          info.pattern == g.patterns.front())
        ++line.runs;
    }
    for (const nlohmann::json& a : sf.axes) {
      GridAxis axis{a["path"].get<std::string>(), {}};
      std::set<double> seen;
      for (std::size_t i = 0; i < d.o.plan.points.size(); ++i) {
        const PointInfo& info = d.o.plan.info[i];
        if (info.study != Study::snake || info.subfigure != sf.id) continue;
        const double v = axis.path == "gait.alpha_deg"     ? info.alpha_deg
                         : axis.path == "gait.omega_deg_s" ? info.omega_deg_s
                         : axis.path == "gait.delta_deg"   ? info.delta_deg
                                                           : kNaN;
        if (std::isfinite(v) && seen.insert(v).second) axis.values.push_back(v);
      }
      std::sort(axis.values.begin(), axis.values.end());
      line.axes.push_back(std::move(axis));
    }
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace

TableFindings table_findings(const Data& d) {
  const Grids& g = d.o.grids;
  TableFindings tf;
  tf.grids = grid_lines(d);
  std::map<std::string, std::vector<double>> by_quantity;
  double worst = 0;
  int table_no = 2;
  for (const std::string& pattern : g.patterns) {
    SnakeTable table{pattern == "lateral" ? 2 : (pattern == "eel" ? 3 : table_no), pattern, {}};
    ++table_no;
    for (int n : g.links)
      for (const Subfigure& sf : g.subfigures) {
        TableLine line;
        line.n = n;
        line.sf = &sf;
        line.figure = pattern == "lateral" ? "3" + sf.id + "/4" + sf.id : "5" + sf.id + "/6" + sf.id;
        line.paper = &g.tables.at(pattern).at(n).at(sf.id);
        line.paper_values = {line.paper->max_es_j, line.paper->min_es_j, line.paper->max_cot, line.paper->min_cot};
        const auto grp = d.group(pattern, n, sf.id);
        line.has_runs = !grp.empty();
        if (line.has_runs) {
          auto e = [](const Run& r) { return r.e(); };
          auto c = [](const Run& r) { return r.cot(); };
          line.ext = {*arg_best(grp, e, true), *arg_best(grp, e, false), *arg_best(grp, c, true),
                      *arg_best(grp, c, false)};
          line.ours = {line.ext[0].e(), line.ext[1].e(), line.ext[2].cot(), line.ext[3].cot()};
          for (int k = 0; k < 4; ++k) {
            const double r = rel(line.ours[k], line.paper_values[k]);
            line.rel[k] = r;
            if (!std::isfinite(r)) continue;
            tf.abs_rel.push_back(std::abs(r));
            by_quantity[kQuantities[k]].push_back(std::abs(r));
            if (std::abs(r) > worst) {
              worst = std::abs(r);
              tf.worst =
                  WorstEntry{kQuantities[k], pattern, sf.id, n, line.paper_values[k], line.ours[k], r, line.ext[k]};
            }
          }
        }
        table.lines.push_back(std::move(line));
      }
    tf.tables.push_back(std::move(table));
  }
  if (!tf.abs_rel.empty()) {
    tf.median_abs_rel = median(tf.abs_rel);
    const auto within = [&](double lim) {
      return static_cast<std::size_t>(
          std::count_if(tf.abs_rel.begin(), tf.abs_rel.end(), [&](double v) { return v <= lim; }));
    };
    tf.within_15 = within(0.15);
    tf.within_40 = within(0.40);
    tf.within_100 = within(1.0);
    for (const char* q : kQuantities)
      if (by_quantity.count(q)) tf.median_by_quantity.emplace_back(q, median(by_quantity[q]));
  }

  // Gaits that barely advance: they dominate the maxima and are worth knowing about.
  for (const std::string& pattern : g.patterns)
    for (int n : g.links)
      for (const Subfigure& sf : g.subfigures) {
        const auto grp = d.group(pattern, n, sf.id);
        std::vector<double> times;
        for (const Run& r : grp) times.push_back(r.time());
        const double med = median(times);
        for (const Run& r : grp)
          if (grp.size() >= 3 && r.time() > 5 * med) tf.slow.push_back(SlowGait{pattern, sf.id, n, r, med});
      }
  return tf;
}

Claim1 claim1(const Data& d) {
  const Grids& g = d.o.grids;
  Claim1 c;
  bool pass = true;
  const bool both = std::count(g.patterns.begin(), g.patterns.end(), "eel") &&
                    std::count(g.patterns.begin(), g.patterns.end(), "lateral");
  for (int n : g.links) {
    Claim1Row row;
    row.n = n;
    std::vector<double> ratios;
    for (const Subfigure& sf : g.subfigures) {
      std::pair<std::size_t, std::size_t> sub{0, 0};
      for (std::size_t cell = 0; both && cell < d.cells(sf.id); ++cell) {
        const Run* e = d.cell("eel", n, sf.id, cell);
        const Run* l = d.cell("lateral", n, sf.id, cell);
        if (!e || !l) continue;
        ++row.total;
        ++sub.second;
        ratios.push_back(e->cot() / l->cot());
        if (e->cot() < l->cot()) {
          ++row.wins;
          ++sub.first;
        }
      }
      row.subs.push_back(sub);
      if (both) {
        const TableEntry &pe = g.tables.at("eel").at(n).at(sf.id), &pl = g.tables.at("lateral").at(n).at(sf.id);
        row.paper_wins += (pe.max_es_j < pl.max_es_j) + (pe.min_es_j < pl.min_es_j);
        row.paper_total += 2;
        const auto ge = d.group("eel", n, sf.id), gl = d.group("lateral", n, sf.id);
        if (!ge.empty() && !gl.empty()) {
          auto e = [](const Run& r) { return r.e(); };
          row.our_wins += (arg_best(ge, e, true)->e() < arg_best(gl, e, true)->e()) +
                          (arg_best(ge, e, false)->e() < arg_best(gl, e, false)->e());
          row.our_total += 2;
        }
      }
    }
    row.frac = row.total ? static_cast<double>(row.wins) / static_cast<double>(row.total) : kNaN;
    row.median_ratio = median(ratios);
    if (row.our_total && n > 10) c.table_pass = c.table_pass && 2 * row.our_wins > row.our_total;
    if (row.our_total && n < 10) c.table_pass = c.table_pass && 2 * row.our_wins < row.our_total;
    if (row.paper_total && n > 10) c.paper_table_pass = c.paper_table_pass && 2 * row.paper_wins > row.paper_total;
    if (row.paper_total && n < 10) c.paper_table_pass = c.paper_table_pass && 2 * row.paper_wins < row.paper_total;
    if (row.total && n > 10) {
      c.judged = true;
      pass = pass && row.frac > 0.5;
    }
    if (row.total && n < 10) {
      c.judged = true;
      pass = pass && row.frac < 0.5;
    }
    c.rows.push_back(std::move(row));
  }
  c.pass = pass && c.judged;
  return c;
}

Claim2 claim2(const Data& d) {
  const Grids& g = d.o.grids;
  Claim2 c;
  std::vector<int> links = g.links;
  std::sort(links.begin(), links.end());
  for (const std::string& pattern : g.patterns) {
    for (const Subfigure& sf : g.subfigures) {
      Claim2Row row{pattern, &sf, 0, 0, 0, {}};
      for (std::size_t cell = 0; cell < d.cells(sf.id); ++cell) {
        std::vector<const Run*> seq;
        for (int n : links) seq.push_back(d.cell(pattern, n, sf.id, cell));
        if (std::count(seq.begin(), seq.end(), nullptr)) continue;
        ++row.total;
        bool ge = true, gc = true;
        for (std::size_t k = 1; k < seq.size(); ++k) {
          ge = ge && seq[k]->e() > seq[k - 1]->e();
          gc = gc && seq[k]->cot() > seq[k - 1]->cot();
        }
        if (!ge) c.energy_breaks.push_back(EnergyBreak{pattern, sf.id, seq});
        row.energy_ok += ge;
        row.cot_ok += gc;
      }
      c.energy_ok += row.energy_ok;
      c.cot_ok += row.cot_ok;
      c.total += row.total;
      auto grows = [&](auto field) {
        bool ok = true;
        for (std::size_t k = 1; k < links.size(); ++k)
          ok = ok && field(g.tables.at(pattern).at(links[k]).at(sf.id)) >
                         field(g.tables.at(pattern).at(links[k - 1]).at(sf.id));
        return ok;
      };
      row.paper_grows = {
          grows([](const TableEntry& e) { return e.max_es_j; }), grows([](const TableEntry& e) { return e.min_es_j; }),
          grows([](const TableEntry& e) { return e.max_cot; }), grows([](const TableEntry& e) { return e.min_cot; })};
      c.rows.push_back(std::move(row));
    }
  }
  c.energy = c.total && c.energy_ok == c.total;
  c.cot = c.total && c.cot_ok == c.total;
  return c;
}

}  // namespace eelab::sweep::paper::report
