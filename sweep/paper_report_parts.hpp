#pragma once
// The parts of `eelab paper`'s report, internal to sweep/: the runs of an outcome grouped by
// study (Data) and the number and text formats (paper_report_format.cpp). The findings computed
// from a Data are in sweep/paper_findings.hpp; the Markdown and JSON writers only format them.
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sweep/paper.hpp"

namespace eelab::sweep::paper::report {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Significant-digit format without the "e+05" noise: 2.2574e5, 0.0451, 5634.9.
std::string num(double v, int sig = 5);
std::string pct(double rel);  // "+1.2 %"
std::string fixed(double v, int decimals);
std::string verdict(bool pass);  // "**PASS**" / "**FAIL**"
double rel(double ours, double paper);

struct Run {
  const PointInfo* info;
  const Row* row;
  double e() const { return row->result->energy_j; }
  double cot() const { return row->result->cot.value_or(kNaN); }
  double speed() const { return row->result->mean_speed_m_s; }
  double surge() const { return row->result->max_forward_speed_m_s; }
  double time() const { return row->result->time_s; }
};

inline bool usable(const std::optional<Row>& r) { return r && r->status == "completed" && r->result && r->result->cot; }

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
      if (o.plan.info[i].study == Study::snake && o.plan.info[i].subfigure == sub)
        m = std::max(m, o.plan.info[i].cell + 1);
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

std::string gait_text(const Run& r);
std::string range_text(const nlohmann::json& range);
std::string solver_text(const Outcome& o);
// The clock time: "2026-12-12 16:08:12 UTC" for people (the markdown), RFC 3339 for the JSON.
std::string utc_now(const char* format = "%Y-%m-%d %H:%M:%S UTC");

}  // namespace eelab::sweep::paper::report
