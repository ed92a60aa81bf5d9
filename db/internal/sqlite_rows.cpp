// Row mapping of the SQLite store (see db/internal/sqlite_rows.hpp): result rows to records.
#include "db/internal/sqlite_rows.hpp"

#include <type_traits>

#include "db/internal/validation.hpp"

namespace eelab::db::detail {

RunRecord read_run(const sql::Statement& s, bool docs) {
  RunRecord r;
  r.id = s.text(0);
  r.robot = s.text(1);
  r.status = parse_run_state(s.text(2)).value_or(RunState::failed);
  r.created_at = s.text(3);
  r.started_at = s.opt_text(4);
  r.finished_at = s.opt_text(5);
  r.version = s.text(6);
  r.request_hash = s.text(7);
  r.idempotency_key = s.opt_text(8);
  r.sweep_id = s.opt_text(9);
  r.tags = parse_tags(s.text(10));
  r.note = s.text(11);
  r.message = s.text(12);
  int col = kFirstSummaryColumn;
  for_each_summary_column(r.summary, [&](const SummaryColumn&, auto& value) {
    using T = typename std::decay_t<decltype(value)>::value_type;
    if constexpr (std::is_same_v<T, std::int64_t>) value = s.opt_int64(col);
    else if constexpr (std::is_same_v<T, double>) value = s.opt_real(col);
    else value = s.opt_text(col);
    ++col;
  });
  r.sample_rows = s.opt_int64(kSampleRowsColumn).value_or(0);
  if (docs) {
    r.request_json = s.text(kDocColumn);
    r.normalized_request_json = s.text(kDocColumn + 1);
    r.result_json = s.opt_text(kDocColumn + 2);
  }
  return r;
}

SweepRecord read_sweep(const sql::Statement& s) {
  SweepRecord r;
  r.id = s.text(0);
  r.created_at = s.text(1);
  r.updated_at = s.text(2);
  r.status = parse_sweep_state(s.text(3)).value_or(SweepState::failed);
  r.spec_json = s.text(4);
  r.total = s.int64(5);
  r.done = s.int64(6);
  r.failed = s.int64(7);
  r.message = s.text(8);
  return r;
}

std::string index_of(const detail::FieldInfo& f) {
  return f.name == "id" ? std::string("sqlite_autoindex_runs_1") : "runs_by_" + std::string(f.name);
}

std::string get_run_sql() {
  return std::string("SELECT ") + kRunColumns + kDocColumns + " FROM runs r" + kDocJoin + " WHERE r.id = ?";
}

}  // namespace eelab::db::detail
