#include "sweep/paper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/field_path.hpp"
#include "sweep/axis.hpp"
#include "sweep/row_io.hpp"

namespace eelab::sweep::paper {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& field, const json& value, const std::string& limit) {
  api::Problem p;
  p.type = "/problems/invalid-paper-grids";
  p.title = "Invalid paper grids file";
  p.status = 422;
  p.detail = field + " (" + limit + ")";
  p.errors.push_back({field, value, limit});
  throw api::ProblemError(std::move(p));
}

const json& need(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad(where.empty() ? key : where + "." + key, nullptr, "required");
  return j[key];
}
const json& need_object(const json& j, const std::string& key, const std::string& where) {
  const json& v = need(j, key, where);
  if (!v.is_object()) bad(where + "." + key, v, "an object");
  return v;
}
double need_number(const json& j, const std::string& key, const std::string& where) {
  const json& v = need(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(where + "." + key, v, "a finite number");
  return v.get<double>();
}
std::string opt_string(const json& j, const std::string& key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

// The values of a sweep-file range object (used to check it once at load time).
std::vector<json> range_values(const std::string& path, const json& range, const std::string& where) {
  try {
    return axis_from_json({{"path", path}, {"range", range}}, where).values;
  } catch (const api::ProblemError& e) {
    const auto& errs = e.problem().errors;
    bad(where, range, errs.empty() ? e.problem().detail : errs.front().limit);
  }
}

json with_solver(const json& base, const json& solver) {
  json r = base;
  for (const auto& [k, v] : solver.items()) r["solver"][k] = v;
  return r;
}

}  // namespace

Grids parse_grids(const json& doc, const std::string& origin) {
  Grids g;
  g.origin = origin;
  if (!doc.is_object()) bad("", doc, "the grids file is a JSON object");
  g.solver = need_object(doc, "solver", "");

  const json& quick = need_object(doc, "quick", "");
  const json& qc = need(quick, "snake_axis_count", "quick");
  if (!qc.is_number_integer() || qc.get<int>() < 1 || qc.get<int>() > 100)
    bad("quick.snake_axis_count", qc, "an integer 1..100");
  g.quick_axis_count = qc.get<int>();
  g.quick_rov_fine_range = need_object(quick, "rov_fine_grid", "quick");
  if (quick.contains("solver")) g.quick_solver = need_object(quick, "solver", "quick");

  const json& rov = need_object(doc, "rov", "");
  g.rov_base = need_object(rov, "base", "rov");
  const json& axis = need(rov, "axis", "rov");
  if (!axis.is_string()) bad("rov.axis", axis, "a field path, e.g. thrust.tau[0]");
  g.rov_axis = axis.get<std::string>();
  const json& pg = need_object(rov, "paper_grid", "rov");
  g.rov_paper_range = need_object(pg, "range", "rov.paper_grid");
  g.rov_paper_note = opt_string(pg, "note");
  g.rov_fine_range = need_object(need_object(rov, "fine_grid", "rov"), "range", "rov.fine_grid");
  range_values(g.rov_axis, g.rov_paper_range, "rov.paper_grid.range");
  range_values(g.rov_axis, g.rov_fine_range, "rov.fine_grid.range");
  range_values(g.rov_axis, g.quick_rov_fine_range, "quick.rov_fine_grid");
  const json& pub = need_object(rov, "published", "rov");
  g.rov_energy_min_j = need_number(pub, "energy_min_j", "rov.published");
  g.rov_energy_max_j = need_number(pub, "energy_max_j", "rov.published");
  g.rov_cot_min = need_number(pub, "cot_min", "rov.published");
  g.rov_cot_max = need_number(pub, "cot_max", "rov.published");
  g.rov_source = opt_string(pub, "source");

  const json& snake = need_object(doc, "snake", "");
  g.snake_base = need_object(snake, "base", "snake");
  g.snake_grid_note = opt_string(snake, "grid_note");
  const json& links = need(snake, "links", "snake");
  if (!links.is_array() || links.empty()) bad("snake.links", links, "a non-empty array of link counts");
  for (const json& n : links) {
    if (!n.is_number_integer() || n.get<int>() < 2) bad("snake.links", links, "integers >= 2");
    g.links.push_back(n.get<int>());
  }
  const json& patterns = need(snake, "patterns", "snake");
  if (!patterns.is_array() || patterns.empty()) bad("snake.patterns", patterns, "a non-empty array");
  for (const json& p : patterns) {
    if (!p.is_string() || (p != "lateral" && p != "eel")) bad("snake.patterns", patterns, "\"lateral\" and/or \"eel\"");
    g.patterns.push_back(p.get<std::string>());
  }
  const json& subs = need(snake, "subfigures", "snake");
  if (!subs.is_array() || subs.empty()) bad("snake.subfigures", subs, "a non-empty array");
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const std::string where = "snake.subfigures[" + std::to_string(i) + "]";
    const json& s = subs[i];
    Subfigure sf;
    const json& id = need(s, "id", where);
    if (!id.is_string() || id.get<std::string>().empty()) bad(where + ".id", id, "a non-empty string");
    sf.id = id.get<std::string>();
    sf.note = opt_string(s, "note");
    if (s.contains("fixed")) {
      if (!s["fixed"].is_object()) bad(where + ".fixed", s["fixed"], "an object path → value");
      sf.fixed = s["fixed"];
      for (const auto& [path, v] : sf.fixed.items()) {
        if (v.is_object() && (!v.contains("body_waves") || !v["body_waves"].is_number() || v.size() != 1))
          bad(where + ".fixed." + path, v, "a value, or {\"body_waves\": k} for delta = 360 deg k/(n-1)");
        if (v.is_object() && path != "gait.delta_deg")
          bad(where + ".fixed." + path, v, "{\"body_waves\": k} is only for gait.delta_deg");
      }
    }
    const json& axes = need(s, "axes", where);
    if (!axes.is_array()) bad(where + ".axes", axes, "an array of sweep-file axes");
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string aw = where + ".axes[" + std::to_string(k) + "]";
      try {
        axis_from_json(axes[k], aw);
      } catch (const api::ProblemError& e) {
        const auto& errs = e.problem().errors;
        bad(aw, axes[k], errs.empty() ? e.problem().detail : errs.front().field + ": " + errs.front().limit);
      }
      sf.axes.push_back(axes[k]);
    }
    g.subfigures.push_back(std::move(sf));
  }
  const json& pubs = need_object(snake, "published", "snake");
  g.tables_source = opt_string(pubs, "source");
  for (const std::string& pattern : g.patterns) {
    const json& tp = need_object(pubs, pattern, "snake.published");
    for (int n : g.links) {
      const std::string ns = std::to_string(n);
      const json& tn = need_object(tp, ns, "snake.published." + pattern);
      for (const Subfigure& sf : g.subfigures) {
        const std::string where = "snake.published." + pattern + "." + ns;
        const json& e = need_object(tn, sf.id, where);
        const std::string w = where + "." + sf.id;
        g.tables[pattern][n][sf.id] = {need_number(e, "max_es_j", w), need_number(e, "min_es_j", w),
                                       need_number(e, "max_cot", w), need_number(e, "min_cot", w)};
      }
    }
  }
  return g;
}

Grids builtin_grids() {
  return parse_grids(json::parse(builtin_grids_text()), "data/paper_grids.json (the copy built into this binary)");
}

const char* study_file(Study s, const std::string& pattern) {
  switch (s) {
    case Study::rov_paper_grid: return "rov_paper_grid.csv";
    case Study::rov_fine_grid: return "rov_fine_grid.csv";
    case Study::snake: return pattern == "eel" ? "snake_eel.csv" : "snake_lateral.csv";
  }
  return "study.csv";
}

namespace {

// Axis values of a sub-figure; quick mode keeps `count` evenly spaced values (ends included).
std::vector<Axis> subfigure_axes(const Subfigure& sf, bool quick, int count) {
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < sf.axes.size(); ++k) {
    json a = sf.axes[k];
    if (quick) {
      if (a.contains("range")) {
        json r = a["range"];
        r.erase("step");
        r["count"] = count;
        a["range"] = r;
      }
    }
    Axis axis = axis_from_json(a, "axes[" + std::to_string(k) + "]");
    if (quick && !a.contains("range") && axis.values.size() > static_cast<std::size_t>(count)) {
      // A value list: keep `count` of them, spread over it, ends included.
      std::vector<json> v;
      const std::size_t m = axis.values.size();
      for (int i = 0; i < count; ++i)
        v.push_back(
            axis.values[count == 1 ? 0 : (m - 1) * static_cast<std::size_t>(i) / static_cast<std::size_t>(count - 1)]);
      axis.values = v;
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

}  // namespace

Plan build_plan(const Grids& g, bool quick) {
  Plan plan;
  auto add = [&](Columns columns, const json& request, PointInfo info) {
    const std::size_t index = plan.points.size();
    Point p = make_point(index, std::move(columns), request);
    if (p.spec && p.spec->robot == RobotKind::snake) {
      info.alpha_deg = p.spec->snake.gait.alpha_deg;
      info.omega_deg_s = p.spec->snake.gait.omega_deg_s;
      info.delta_deg = p.spec->snake.gait.delta_deg;
      if (p.columns.size() == 6) {  // the gait columns hold the values actually run
        p.columns[3].second = info.alpha_deg;
        p.columns[4].second = info.omega_deg_s;
        p.columns[5].second = info.delta_deg;
      }
    }
    plan.points.push_back(std::move(p));
    plan.info.push_back(std::move(info));
  };

  json solver = g.solver;
  if (quick)
    for (const auto& [k, v] : g.quick_solver.items()) solver[k] = v;
  // ROV: the paper's coarse grid, then the fine grid.
  const json rov_base = with_solver(g.rov_base, solver);
  const json rov_defaults = api::default_request_for(rov_base);
  for (const Study study : {Study::rov_paper_grid, Study::rov_fine_grid}) {
    const json& range =
        study == Study::rov_paper_grid ? g.rov_paper_range : (quick ? g.quick_rov_fine_range : g.rov_fine_range);
    const Axis axis = axis_from_json({{"path", g.rov_axis}, {"range", range}}, "rov");
    for (const json& v : axis.values) {
      json request = rov_base;
      api::set_field(request, g.rov_axis, v, rov_defaults);
      PointInfo info;
      info.study = study;
      info.tau_x_n = v.get<double>();
      add({{g.rov_axis, v}}, request, info);
    }
  }

  // Snake: n × pattern × sub-figure, each sub-figure a product of its axes.
  const json snake_base = with_solver(g.snake_base, solver);
  const json snake_defaults = api::default_request_for(snake_base);
  for (const std::string& pattern : g.patterns) {
    for (int n : g.links) {
      for (const Subfigure& sf : g.subfigures) {
        const std::vector<Axis> axes = subfigure_axes(sf, quick, g.quick_axis_count);
        std::size_t cells = 1;
        for (const Axis& a : axes) cells *= a.values.size();
        std::vector<std::size_t> digit(axes.size(), 0);
        for (std::size_t cell = 0; cell < cells; ++cell) {
          json request = snake_base;
          api::set_field(request, "snake.links", n, snake_defaults);
          api::set_field(request, "gait.pattern", pattern, snake_defaults);
          for (const auto& [path, v] : sf.fixed.items()) {
            if (v.is_object())
              api::set_field(request, path, tidy(360.0 * v["body_waves"].get<double>() / (n - 1)), snake_defaults);
            else api::set_field(request, path, v, snake_defaults);
          }
          for (std::size_t k = 0; k < axes.size(); ++k)
            api::set_field(request, axes[k].path, axes[k].values[digit[k]], snake_defaults);
          PointInfo info;
          info.study = Study::snake;
          info.links = n;
          info.pattern = pattern;
          info.subfigure = sf.id;
          info.cell = cell;
          const json gait = request.value("gait", json::object());
          add({{"links", n},
               {"gait.pattern", pattern},
               {"subfigure", sf.id},
               {"gait.alpha_deg", gait.value("alpha_deg", json())},
               {"gait.omega_deg_s", gait.value("omega_deg_s", json())},
               {"gait.delta_deg", gait.value("delta_deg", json())}},
              request, info);
          for (std::size_t k = axes.size(); k-- > 0;) {
            if (++digit[k] < axes[k].values.size()) break;
            digit[k] = 0;
          }
        }
      }
    }
  }
  return plan;
}

Outcome run(const Grids& grids, const Options& options) {
  Outcome out;
  out.grids = grids;
  out.quick = options.quick;
  out.plan = build_plan(grids, options.quick);
  require_valid(out.plan.points);
  out.rows.assign(out.plan.points.size(), std::nullopt);
  SweepOptions so;
  so.jobs = options.jobs;
  so.cancel = options.cancel;
  so.on_progress = options.on_progress;
  so.progress_interval_s = options.progress_interval_s;
  so.runner = options.runner;
  so.on_row = [&](const Row& row) {
    out.rows[row.index] = row;
    if (options.on_row) options.on_row(out.plan.points[row.index], row);
  };
  // Longest first, so that no long run is left alone at the end: the snake by decreasing n
  // (the cost of a step grows with n), the ROV (milliseconds a run) last.
  std::vector<Point> order = out.plan.points;
  std::stable_sort(order.begin(), order.end(), [&](const Point& a, const Point& b) {
    return out.plan.info[a.index].links > out.plan.info[b.index].links;
  });
  out.summary = run_sweep(order, so);
  return out;
}

std::string study_csv(const Outcome& o, Study study, const std::string& pattern) {
  std::ostringstream text;
  bool header = true;
  std::size_t k = 0;
  for (std::size_t i = 0; i < o.plan.points.size(); ++i) {
    const PointInfo& info = o.plan.info[i];
    if (info.study != study || (study == Study::snake && info.pattern != pattern)) continue;
    if (header) {
      text << csv_record(csv_header(label_names(o.plan.points[i].columns)));
      header = false;
    }
    const std::size_t pos = k++;
    if (!o.rows[i]) continue;  // never finished (cancelled)
    Row row = *o.rows[i];
    row.index = pos;
    text << csv_record(row_cells(row));
  }
  return text.str();
}

std::vector<std::string> write_outputs(const Outcome& o, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create \"" + dir + "\": " + ec.message());
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(dir) / name).string();
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write \"" + path + "\"");
    written.push_back(path);
  };
  put(study_file(Study::rov_paper_grid), study_csv(o, Study::rov_paper_grid));
  put(study_file(Study::rov_fine_grid), study_csv(o, Study::rov_fine_grid));
  for (const std::string& pattern : o.grids.patterns)
    put(study_file(Study::snake, pattern), study_csv(o, Study::snake, pattern));
  if (!o.summary.cancelled) {
    put("report.md", report_markdown(o));
    put("report.json", report_json(o).dump(2) + "\n");
  }
  return written;
}

}  // namespace eelab::sweep::paper
