#pragma once
// The SELECT list of a run, the same in both backends (SQLite and PostgreSQL read it with
// read_run() in db/internal/sqlite_rows.cpp and postgres_rows.cpp): the record's own columns,
// then the summary columns in db/summary_columns.hpp's order, then the sample count; the
// documents (kDocColumns) follow when asked for. Internal to db/.

#include <string>

#include "db/summary_columns.hpp"

namespace eelab::db::detail {

inline constexpr int kFirstSummaryColumn = 13;  // after r.message
inline constexpr int kSampleRowsColumn = kFirstSummaryColumn + static_cast<int>(kSummaryColumns.size());
inline constexpr int kDocColumn = kSampleRowsColumn + 1;  // first column after kRunColumns
inline const std::string kRunColumnsBeforeSamples =
    "r.id, r.robot, r.status, r.created_at, r.started_at, r.finished_at, r.version, r.request_hash, "
    "r.idempotency_key, r.sweep_id, r.tags, r.note, r.message, " +
    summary_column_list(Written::any, "", "r.");
inline const std::string kRunColumns =
    kRunColumnsBeforeSamples + ", (SELECT s.row_count FROM samples s WHERE s.run_id = r.id)";
// The list pages' columns: the same with NULL for the sample count, which no page shows (a lookup
// in `samples` per row spared); list_runs() leaves RunRecord::sample_rows 0.
inline const std::string kListColumns = kRunColumnsBeforeSamples + ", NULL";
// "?, ?, …": n placeholders.
inline std::string placeholders(int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += i ? ", ?" : "?";
  return out;
}
inline constexpr const char* kDocColumns = ", d.request, d.normalized_request, d.result";
inline constexpr const char* kDocJoin = " LEFT JOIN run_documents d ON d.run_id = r.id";
inline constexpr const char* kSweepColumns = "id, created_at, updated_at, status, spec, total, done, failed, message";

}  // namespace eelab::db::detail
