#pragma once
// Row mapping of the SQLite store: the column lists every read of a run or a sweep selects, and
// the functions turning one result row of those lists into a RunRecord or a SweepRecord (the
// order of the columns here and the indices in read_run()/read_sweep() go together). Also the
// name of the index behind each sortable field, which the list query's plan names. Internal to
// db/ (includes sqlite3.h through db/internal/sqlite.hpp).

#include <string>

#include "db/internal/query_plan.hpp"
#include "db/internal/sqlite.hpp"
#include "db/records.hpp"

namespace eelab::db::detail {

// Columns of a run as every read selects them; read_run() depends on this order.
inline constexpr const char* kRunColumns =
    "r.id, r.robot, r.status, r.created_at, r.started_at, r.finished_at, r.version, r.request_hash, "
    "r.idempotency_key, r.sweep_id, r.tags, r.note, r.message, "
    "r.links, r.pattern, r.alpha_deg, r.omega_deg_s, r.delta_deg, r.gamma_deg, r.tau_x_n, r.solver_method, r.rtol, "
    "r.distance_m, r.time_s, r.energy_j, r.cot, r.mean_power_w, r.mean_speed_m_s, r.energy_balance_residual, "
    "(SELECT s.row_count FROM samples s WHERE s.run_id = r.id)";
inline constexpr int kDocColumn = 30;  // first column after kRunColumns
inline constexpr const char* kDocColumns = ", d.request, d.normalized_request, d.result";
inline constexpr const char* kDocJoin = " LEFT JOIN run_documents d ON d.run_id = r.id";
inline constexpr const char* kSweepColumns = "id, created_at, updated_at, status, spec, total, done, failed, message";

// One row of kRunColumns (followed by kDocColumns when `docs`).
RunRecord read_run(const sql::Statement& s, bool docs);
// One row of kSweepColumns.
SweepRecord read_sweep(const sql::Statement& s);

// The index of a sortable field: (field, id), created by schema version 2; the primary key's for id.
std::string index_of(const FieldInfo& f);

// SELECT of one run with its documents, by id (one parameter).
std::string get_run_sql();

}  // namespace eelab::db::detail
