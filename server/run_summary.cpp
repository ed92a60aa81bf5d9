#include "server/run_summary.hpp"

#include "server/http_message.hpp"

namespace eelab::server {

using nlohmann::json;

json summary_document(const db::RunRecord& r) {
  const auto& s = r.summary;
  return {{"id", r.id},
          {"status", db::to_string(r.status)},
          {"robot", r.robot},
          {"created_at", r.created_at},
          {"started_at", json_or_null(r.started_at)},
          {"finished_at", json_or_null(r.finished_at)},
          {"sweep_id", json_or_null(r.sweep_id)},
          {"tags", r.tags},
          {"note", r.note},
          {"links", json_or_null(s.links)},
          {"pattern", json_or_null(s.pattern)},
          {"alpha_deg", json_or_null(s.alpha_deg)},
          {"omega_deg_s", json_or_null(s.omega_deg_s)},
          {"delta_deg", json_or_null(s.delta_deg)},
          {"gamma_deg", json_or_null(s.gamma_deg)},
          {"tau_x_n", json_or_null(s.tau_x_n)},
          {"solver_method", json_or_null(s.solver_method)},
          {"rtol", json_or_null(s.rtol)},
          {"distance_m", json_or_null(s.distance_m)},
          {"time_s", json_or_null(s.time_s)},
          {"energy_j", json_or_null(s.energy_j)},
          {"cot", json_or_null(s.cot)},
          {"mean_power_w", json_or_null(s.mean_power_w)},
          {"mean_speed_m_s", json_or_null(s.mean_speed_m_s)},
          {"energy_balance_residual", json_or_null(s.energy_balance_residual)},
          {"request_hash", r.request_hash},
          {"version", r.version}};
}

void write_summary(api::JsonWriter& w, const db::RunRecord& r) {
  const auto& s = r.summary;
  // The keys of summary_document in dump()'s (ascending) order.
  w.begin_object();
  w.key("alpha_deg");
  w.value(s.alpha_deg);
  w.key("cot");
  w.value(s.cot);
  w.key("created_at");
  w.value(r.created_at);
  w.key("delta_deg");
  w.value(s.delta_deg);
  w.key("distance_m");
  w.value(s.distance_m);
  w.key("energy_balance_residual");
  w.value(s.energy_balance_residual);
  w.key("energy_j");
  w.value(s.energy_j);
  w.key("finished_at");
  w.value(r.finished_at);
  w.key("gamma_deg");
  w.value(s.gamma_deg);
  w.key("id");
  w.value(r.id);
  w.key("links");
  w.value(s.links);
  w.key("mean_power_w");
  w.value(s.mean_power_w);
  w.key("mean_speed_m_s");
  w.value(s.mean_speed_m_s);
  w.key("note");
  w.value(r.note);
  w.key("omega_deg_s");
  w.value(s.omega_deg_s);
  w.key("pattern");
  w.value(s.pattern);
  w.key("request_hash");
  w.value(r.request_hash);
  w.key("robot");
  w.value(r.robot);
  w.key("rtol");
  w.value(s.rtol);
  w.key("solver_method");
  w.value(s.solver_method);
  w.key("started_at");
  w.value(r.started_at);
  w.key("status");
  w.value(db::to_string(r.status));
  w.key("sweep_id");
  w.value(r.sweep_id);
  w.key("tags");
  w.value(r.tags);
  w.key("tau_x_n");
  w.value(s.tau_x_n);
  w.key("time_s");
  w.value(s.time_s);
  w.key("version");
  w.value(r.version);
  w.end_object();
}

}  // namespace eelab::server
