// The Markdown report of `eelab paper`: every number in its tables is computed from the rows
// of this run; the paper's numbers come from the grids document (data/paper_grids.json).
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
#include "sweep/progress_text.hpp"
#include "sweep/stats.hpp"

namespace eelab::sweep::paper {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Significant-digit format without the "e+05" noise: 2.2574e5, 0.0451, 5634.9.
std::string num(double v, int sig = 5) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e6 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
    std::string s = buf;
    const auto e = s.find('e');
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    if (mant.find('.') != std::string::npos) {
      while (mant.back() == '0') mant.pop_back();
      if (mant.back() == '.') mant.pop_back();
    }
    const int exp = std::stoi(ex);
    return mant + "e" + std::to_string(exp);
  }
  std::snprintf(buf, sizeof buf, "%.*g", sig, v);
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) s = s.substr(0, e) + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  return s;
}
std::string pct(double rel) {
  if (!std::isfinite(rel)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * rel);
  return buf;
}
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string verdict(bool pass) { return pass ? "**PASS**" : "**FAIL**"; }
double rel(double ours, double paper) { return paper != 0 ? (ours - paper) / paper : kNaN; }

struct Run {
  const PointInfo* info;
  const Row* row;
  double e() const { return row->result->energy_j; }
  double cot() const { return row->result->cot.value_or(kNaN); }
  double speed() const { return row->result->mean_speed_m_s; }
  double surge() const { return row->result->max_forward_speed_m_s; }
  double time() const { return row->result->time_s; }
};

bool usable(const std::optional<Row>& r) { return r && r->status == "completed" && r->result && r->result->cot; }

struct Data {
  const Outcome& o;
  std::vector<Run> rov_paper, rov_fine, snake;  // completed runs
  std::map<std::string, std::size_t> status_count;
  std::size_t not_completed_snake = 0, not_completed_rov = 0;

  explicit Data(const Outcome& out) : o(out) {
    for (std::size_t i = 0; i < o.plan.points.size(); ++i) {
      const PointInfo& info = o.plan.info[i];
      const auto& row = o.rows[i];
      ++status_count[row ? row->status : "not run"];
      if (!usable(row)) {
        (info.study == Study::snake ? not_completed_snake : not_completed_rov)++;
        continue;
      }
      Run r{&info, &*row};
      if (info.study == Study::rov_paper_grid) rov_paper.push_back(r);
      else if (info.study == Study::rov_fine_grid) rov_fine.push_back(r);
      else snake.push_back(r);
    }
  }
  std::vector<Run> group(const std::string& pattern, int n, const std::string& sub) const {
    std::vector<Run> g;
    for (const Run& r : snake)
      if (r.info->pattern == pattern && r.info->links == n && r.info->subfigure == sub) g.push_back(r);
    return g;
  }
  const Run* cell(const std::string& pattern, int n, const std::string& sub, std::size_t c) const {
    for (const Run& r : snake)
      if (r.info->pattern == pattern && r.info->links == n && r.info->subfigure == sub && r.info->cell == c) return &r;
    return nullptr;
  }
  std::size_t cells(const std::string& sub) const {
    std::size_t m = 0;
    for (std::size_t i = 0; i < o.plan.info.size(); ++i)
      if (o.plan.info[i].study == Study::snake && o.plan.info[i].subfigure == sub) m = std::max(m, o.plan.info[i].cell + 1);
    return m;
  }
};

template <class F>
const Run* arg_best(const std::vector<Run>& runs, F value, bool want_max) {
  const Run* best = nullptr;
  for (const Run& r : runs)
    if (!best || (want_max ? value(r) > value(*best) : value(r) < value(*best))) best = &r;
  return best;
}

std::string gait_text(const Run& r) {
  return "α " + num(r.info->alpha_deg, 4) + "°, ω " + num(r.info->omega_deg_s, 4) + "°/s, δ " + num(r.info->delta_deg, 4) + "°";
}

std::string range_text(const nlohmann::json& range) {
  std::string s = num(range.value("from", kNaN), 6) + " to " + num(range.value("to", kNaN), 6);
  if (range.contains("step")) s += " step " + num(range["step"].get<double>(), 6);
  if (range.contains("count")) s += ", " + std::to_string(range["count"].get<long long>()) + " values";
  return s;
}

std::string solver_text(const Outcome& o) {
  std::set<std::string> seen;
  for (const Point& p : o.plan.points) {
    if (!p.spec) continue;
    const SolverSettings& s = p.spec->solver;
    std::string t = std::string(to_string(s.method)) + ", rtol = " + num(s.rtol, 3) + ", atol = " + num(s.atol, 3);
    if (s.max_step_s > 0) t += ", max step " + num(s.max_step_s, 3) + " s";
    seen.insert(t);
  }
  std::string out;
  for (const auto& t : seen) out += (out.empty() ? "" : "; ") + t;
  return out;
}

// The clock time: "2026-12-12 16:08:12 UTC" for people (the markdown), RFC 3339 for the JSON.
std::string utc_now(const char* format = "%Y-%m-%d %H:%M:%S UTC") {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

// ---------------------------------------------------------------- ROV

struct RovFindings {
  const Run *emin = nullptr, *emax = nullptr, *lo = nullptr, *hi = nullptr;  // paper grid: extremes and ends
  const Run *fine_emin = nullptr, *fine_emax = nullptr;
  double factor_lo = kNaN, factor_hi = kNaN, ratio_ours = kNaN, ratio_paper = kNaN;
  double min_cot_physical = kNaN;  // over both grids
};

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
  md << "| τx [N] | time to the 4 m rise [s] | max surge velocity [m/s] | energy [J] | COT |\n|---:|---:|---:|---:|---:|\n";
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
  md << "| min energy [J] | " << num(g.rov_energy_min_j) << " | " << num(f.emin->e(), 6) << " (τx = " << num(f.emin->info->tau_x_n, 6)
     << " N) | " << fixed(g.rov_energy_min_j / f.emin->e(), 2) << " |\n";
  md << "| max energy [J] | " << num(g.rov_energy_max_j) << " | " << num(f.emax->e(), 6) << " (τx = " << num(f.emax->info->tau_x_n, 6)
     << " N) | " << fixed(g.rov_energy_max_j / f.emax->e(), 2) << " |\n";
  md << "| min COT | " << num(g.rov_cot_min) << " | " << num(f.emin->cot(), 5) << " | " << fixed(g.rov_cot_min / f.emin->cot(), 2) << " |\n";
  md << "| max COT | " << num(g.rov_cot_max) << " | " << num(f.emax->cot(), 5) << " | " << fixed(g.rov_cot_max / f.emax->cot(), 2) << " |\n";
  md << "| E(" << num(f.hi->info->tau_x_n, 6) << " N) / E(" << num(f.lo->info->tau_x_n, 6) << " N) | " << fixed(f.ratio_paper, 4)
     << " (max/min) | " << fixed(f.ratio_ours, 4) << " | " << fixed(f.ratio_paper / f.ratio_ours, 4) << " |\n\n";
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
  else
    md << "; the factors at the two ends differ by more than 1 %, so no single scale explains the difference.";
  md << " eelab does not apply any factor; the claims below are judged against both the printed and the physical "
        "values.\n\n";
  if (g.rov_source.size()) md << "Printed values: " << g.rov_source << ".\n\n";

  md << "### Fine grid: τx = " << range_text(d.o.quick ? g.quick_rov_fine_range : g.rov_fine_range) << " N\n\n";
  if (!f.fine_emin) {
    md << "No completed ROV run on the fine grid.\n\n";
    return;
  }
  md << "- minimum energy " << num(f.fine_emin->e(), 6) << " J (COT " << num(f.fine_emin->cot(), 4) << ") at τx = "
     << num(f.fine_emin->info->tau_x_n, 6) << " N\n";
  md << "- maximum energy " << num(f.fine_emax->e(), 6) << " J (COT " << num(f.fine_emax->cot(), 4) << ") at τx = "
     << num(f.fine_emax->info->tau_x_n, 6) << " N\n";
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
                     num(b.info->tau_x_n, 6) + " N (time to the rise " + fixed(a.time(), 2) + " s → " + fixed(b.time(), 2) + " s)";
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
  md << "| τx [N] | time to the 4 m rise [s] | max surge velocity [m/s] | energy [J] | COT |\n|---:|---:|---:|---:|---:|\n";
  for (const Run& r : d.rov_fine)
    md << "| " << num(r.info->tau_x_n, 6) << " | " << fixed(r.time(), 3) << " | " << fixed(r.surge(), 4) << " | "
       << num(r.e(), 6) << " | " << num(r.cot(), 5) << " |\n";
  md << "\n</details>\n\n";
}

// ---------------------------------------------------------------- snake tables

struct TableStats {
  std::vector<double> abs_rel;  // every compared entry
  std::map<std::string, std::vector<double>> by_quantity;
  double worst = 0;
  std::string worst_text;
};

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
        const double v = path == "gait.alpha_deg" ? info.alpha_deg : path == "gait.omega_deg_s" ? info.omega_deg_s
                         : path == "gait.delta_deg" ? info.delta_deg : kNaN;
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
    md << "| n | fig. | max Es paper | max Es eelab | Δ | min Es paper | min Es eelab | Δ | max COT paper | max COT eelab | Δ | "
          "min COT paper | min COT eelab | Δ |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (int n : g.links) {
      for (const Subfigure& sf : g.subfigures) {
        const auto grp = d.group(pattern, n, sf.id);
        const TableEntry& p = g.tables.at(pattern).at(n).at(sf.id);
        md << "| " << n << " | " << (pattern == "lateral" ? "3" : "5") << sf.id << "/" << (pattern == "lateral" ? "4" : "6")
           << sf.id << " |";
        if (grp.empty()) {
          md << " " << num(p.max_es_j) << " | — | — | " << num(p.min_es_j) << " | — | — | " << num(p.max_cot) << " | — | — | "
             << num(p.min_cot) << " | — | — |\n";
          continue;
        }
        const Run* ext[4] = {arg_best(grp, [](const Run& r) { return r.e(); }, true),
                             arg_best(grp, [](const Run& r) { return r.e(); }, false),
                             arg_best(grp, [](const Run& r) { return r.cot(); }, true),
                             arg_best(grp, [](const Run& r) { return r.cot(); }, false)};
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

// ---------------------------------------------------------------- claims

struct ClaimVerdicts {
  std::map<std::string, bool> v;  // "3 printed", "3 physical", ...
  std::map<std::string, std::size_t> printed_outliers;  // runs that fail a claim against the printed ROV value
  double rest_max_cot = kNaN;                           // the highest snake COT without them
};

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
    md << " median COT_eel / COT_lateral | table-style, eelab: eel lower | table-style, paper: eel lower |\n|---:|---:|";
    for (std::size_t k = 0; k < g.subfigures.size(); ++k) md << "---:|";
    md << "---:|---:|---:|\n";
    bool pass = true, judged = false, table_pass = true, paper_table_pass = true;
    const bool both = std::count(g.patterns.begin(), g.patterns.end(), "eel") && std::count(g.patterns.begin(), g.patterns.end(), "lateral");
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
    md << "| pattern | fig. | Es grows | COT grows | paper's Tables: max/min Es grow | max/min COT grow |\n|---|---|---:|---:|---|---|\n";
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
            ok = ok && field(g.tables.at(pattern).at(links[k]).at(sf.id)) > field(g.tables.at(pattern).at(links[k - 1]).at(sf.id));
          return ok ? "yes" : "no";
        };
        md << "| " << pattern << " | (" << sf.id << ") | " << eo << "/" << t << " | " << co << "/" << t << " | "
           << grows([](const TableEntry& e) { return e.max_es_j; }) << " / " << grows([](const TableEntry& e) { return e.min_es_j; })
           << " | " << grows([](const TableEntry& e) { return e.max_cot; }) << " / "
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
  const Run* cot_max = arg_best(d.snake, [](const Run& r) { return r.cot(); }, true);
  const Run* e_max = arg_best(d.snake, [](const Run& r) { return r.e(); }, true);
  auto where = [](const Run* r) {
    return r ? std::string(r->info->pattern) + ", n = " + std::to_string(r->info->links) + ", (" + r->info->subfigure + "), " +
                   gait_text(*r)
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
          md << (i ? "; " : "") << where(over[i]) << " — COT " << num(over[i]->cot(), 4) << ", " << fixed(over[i]->time(), 1)
             << " s to 4 m at " << num(over[i]->speed(), 3) << " m/s";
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
          if (grp.size() >= 2) groups.push_back({pattern + ", n = " + std::to_string(n) + ", (" + sf.id + ")", grp, false});
        }
    bool rov_pass = true, snake_pass = true, any_rov = false, any_snake = false;
    std::vector<std::string> failures;
    double rho_min_snake = 1, rho_min_rov = 1;
    std::size_t snake_groups = 0, snake_ok = 0, rov_groups = 0, rov_ok = 0;
    md << "| group | runs | ρ(speed, COT) | lowest COT at the slowest run | COT monotonic in speed |\n|---|---:|---:|---|---|\n";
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
      md << "| " << grp.name << " | " << grp.runs.size() << " | " << fixed(rho, 3) << " | " << (at_slowest ? "yes" : "no")
         << " | " << (breaks ? "no (" + std::to_string(breaks) + " falls)" : std::string("yes")) << " |\n";
    }
    rov_pass = rov_pass && any_rov;
    snake_pass = snake_pass && any_snake;
    md << "\nROV: " << rov_ok << "/" << rov_groups << " groups pass, lowest ρ " << fixed(rho_min_rov, 3) << " — "
       << verdict(rov_pass) << ". Snake: " << snake_ok << "/" << snake_groups << " groups pass, lowest ρ "
       << fixed(rho_min_snake, 3) << " — " << verdict(snake_pass) << ". Verdict: " << verdict(rov_pass && snake_pass) << ".";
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
    md << "- Claim (" << c << "): " << (a ? "PASS" : "FAIL") << " against the printed ROV values, " << (b ? "PASS" : "FAIL")
       << " against the physical ones — ";
    if (a != b)
      md << "**the verdict changes.** The paper's conclusion rests on ROV energies about " << fixed(rf.factor_lo, 0)
         << " times the physical integral; with the physical values the claim "
         << (b ? "holds" : "does not hold") << ".\n";
    else
      md << "the verdict does not change";
    if (a == b && std::string(c) == "3" && !a && cv.printed_outliers["3"] > 0 && cv.rest_max_cot < g.rov_cot_min &&
        cv.rest_max_cot >= rf.min_cot_physical) {
      md << " on this grid, but only because of the " << cv.printed_outliers["3"]
         << (cv.printed_outliers["3"] == 1 ? " run" : " runs")
         << " listed under (3). Without " << (cv.printed_outliers["3"] == 1 ? "it" : "them")
         << " the highest snake COT is " << num(cv.rest_max_cot, 4) << ": below the printed ROV minimum "
         << num(g.rov_cot_min, 5) << " (PASS) and above the physical one, " << num(rf.min_cot_physical, 4)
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

// The rows of the summary of verdicts (markdown and JSON): the claim, which ROV reading it is
// judged against (claims 3 and 5 compare with the ROV) and its key in ClaimVerdicts.
struct ClaimLine {
  const char* id;
  const char* text;
  const char* against;  // nullptr, "printed" or "physical"
  const char* key;
};
constexpr ClaimLine kClaimLines[] = {
    {"1", "(1) eel-like better for n > 10, lateral for n < 10", nullptr, "1"},
    {"2", "(2) Es grows with n", nullptr, "2 energy"},
    {"2", "(2) COT grows with n", nullptr, "2 cot"},
    {"3", "(3) snake COT below the ROV's lowest", "printed", "3 printed"},
    {"3", "(3) snake COT below the ROV's lowest", "physical", "3 physical"},
    {"4", "(4) slower motion, lower COT (both robots)", nullptr, "4"},
    {"5", "(5) snake energy below the ROV's", "printed", "5 printed"},
    {"5", "(5) snake energy below the ROV's", "physical", "5 physical"},
};

}  // namespace

std::string report_markdown(const Outcome& o) {
  std::ostringstream md;
  const Data d(o);
  const Grids& g = o.grids;
  const double wall = o.summary.wall_time_s;
  md << "# eelab paper — Kelasidi, Pettersen & Gravdahl, \"Energy efficiency of underwater robots\" (IFAC MCMC 2015)\n\n";
  if (o.quick)
    md << "> **Quick mode**: coarse grids (a smoke test). The numbers below are not the reproduction; run `eelab paper` "
          "without `--quick` for that.\n\n";
  md << "## Run\n\n| | |\n|---|---|\n";
  md << "| eelab version | " << api::version_string() << " |\n";
  if (!o.command.empty()) md << "| command | `" << o.command << "` |\n";
  md << "| generated | " << utc_now() << " |\n";
  md << "| grids and published values | " << g.origin << " |\n";
  md << "| solver | " << solver_text(o) << " (the paper: MATLAB ode23tb, rtol = atol = 1e-4) |\n";
  md << "| runs | " << o.plan.points.size() << " (ROV " << d.rov_paper.size() << " on the paper's grid + " << d.rov_fine.size()
     << " on the fine grid; snake " << d.snake.size() + d.not_completed_snake << ") |\n";
  md << "| statuses | ";
  bool first = true;
  for (const auto& [s, c] : d.status_count) {
    md << (first ? "" : ", ") << s << " " << c;
    first = false;
  }
  md << " |\n";
  md << "| threads | " << o.summary.jobs << " |\n";
  md << "| wall time | " << fixed(wall, 2) << " s (" << fixed(wall > 0 ? static_cast<double>(o.summary.done) / wall : 0.0, 1)
     << " runs/s) |\n\n";

  const RovFindings rf = rov_findings(d);
  rov_section(md, d, rf);
  TableStats ts;
  snake_tables(md, d, ts);
  ClaimVerdicts cv;
  claims(md, d, rf, cv);

  md << "## Summary of verdicts\n\n| claim | verdict |\n|---|---|\n";
  for (const ClaimLine& c : kClaimLines)
    md << "| " << c.text << (c.against ? std::string(" — ") + c.against + " ROV values" : "") << " | " << verdict(cv.v[c.key])
       << " |\n";
  md << "\n";

  md << "## Files\n\n";
  md << "- `" << study_file(Study::rov_paper_grid) << "`, `" << study_file(Study::rov_fine_grid) << "`: one row per ROV run\n";
  for (const std::string& p : g.patterns) md << "- `" << study_file(Study::snake, p) << "`: one row per snake run (" << p << ")\n";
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
           {{"entries", ts.abs_rel.size()}, {"median_abs_rel", ts.abs_rel.empty() ? json(nullptr) : json(median(ts.abs_rel))}}},
          {"snake_runs", snake_runs},
          {"claims", claim_list},
          {"markdown", report_markdown(o)}};
}

}  // namespace eelab::sweep::paper
