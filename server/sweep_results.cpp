#include "server/sweep_results.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <string>

#include "server/http_message.hpp"
#include "sweep/row_io.hpp"

namespace eelab::server {

using nlohmann::json;

namespace {

constexpr const char* kNumberColumns[] = {
    "time_s", "distance_m", "energy_j", "cot", "mean_power_w", "mean_speed_m_s", "energy_balance_residual"};

}  // namespace

bool has_outcome(db::RunState s) {
  return s != db::RunState::queued && s != db::RunState::running && s != db::RunState::cancelled;
}

json sweep_results_json(const std::vector<sweep::Point>& points, const std::vector<db::RunRecord>& runs) {
  // The axes: every label in order of first appearance, with its distinct values likewise.
  json axes = json::array();
  std::map<std::string, std::size_t> axis_of;
  for (const sweep::Point& p : points)
    for (const auto& [name, value] : p.columns) {
      auto [it, fresh] = axis_of.emplace(name, axes.size());
      if (fresh) axes.push_back({{"path", name}, {"values", json::array()}});
      json& values = axes[it->second]["values"];
      if (std::find(values.begin(), values.end(), value) == values.end()) values.push_back(value);
    }

  std::map<std::string, std::deque<const db::RunRecord*>> by_hash;
  for (const db::RunRecord& r : runs)
    if (has_outcome(r.status)) by_hash[r.request_hash].push_back(&r);

  json rows = json::array();
  for (const sweep::Point& p : points) {
    auto it = by_hash.find(p.hash);
    if (it == by_hash.end() || it->second.empty()) continue;
    const db::RunRecord& r = *it->second.front();
    it->second.pop_front();
    json point = json::object();
    for (const auto& [name, value] : p.columns) point[name] = value;
    const db::RunSummary& s = r.summary;
    rows.push_back({{"index", p.index},
                    {"point", point},
                    {"run_id", r.id},
                    {"status", db::to_string(r.status)},
                    {"message", r.message},
                    {"time_s", json_or_null(s.time_s)},
                    {"distance_m", json_or_null(s.distance_m)},
                    {"energy_j", json_or_null(s.energy_j)},
                    {"cot", json_or_null(s.cot)},
                    {"mean_power_w", json_or_null(s.mean_power_w)},
                    {"mean_speed_m_s", json_or_null(s.mean_speed_m_s)},
                    {"energy_balance_residual", json_or_null(s.energy_balance_residual)}});
  }
  return {{"axes", axes}, {"rows", rows}};
}

std::string sweep_results_csv(const json& results) {
  std::vector<std::string> header = {"index"};
  for (const json& a : results.at("axes")) header.push_back(a.at("path").get<std::string>());
  for (const char* c : {"run_id", "status", "message"}) header.emplace_back(c);
  for (const char* c : kNumberColumns) header.emplace_back(c);
  std::string out = sweep::csv_record(header);
  for (const json& row : results.at("rows")) {
    std::vector<std::string> cells = {std::to_string(row.at("index").get<std::size_t>())};
    const json& point = row.at("point");
    for (const json& a : results.at("axes")) {
      const auto it = point.find(a.at("path").get<std::string>());
      cells.push_back(it == point.end() ? "" : sweep::cell_text(*it));
    }
    for (const char* c : {"run_id", "status", "message"}) cells.push_back(row.at(c).get<std::string>());
    for (const char* c : kNumberColumns) {
      const json& v = row.at(c);
      cells.push_back(v.is_number() ? sweep::number_text(v.get<double>()) : "");
    }
    out += sweep::csv_record(cells);
  }
  return out;
}

}  // namespace eelab::server
