#pragma once
// Row mapping of the SQLite store: the column lists every read of a run or a sweep selects, and
// the functions turning one result row of those lists into a RunRecord or a SweepRecord (the
// order of the columns here and the indices in read_run()/read_sweep() go together). Also the
// name of the index behind each sortable field, which the list query's plan names. Internal to
// db/ (includes sqlite3.h through db/internal/sqlite.hpp).

#include <string>

#include "db/internal/query_plan.hpp"
#include "db/internal/run_columns.hpp"
#include "db/internal/sqlite.hpp"
#include "db/records.hpp"

namespace eelab::db::detail {

// One row of kRunColumns (followed by kDocColumns when `docs`).
RunRecord read_run(const sql::Statement& s, bool docs);
// One row of kSweepColumns.
SweepRecord read_sweep(const sql::Statement& s);

// The index of a sortable field: (field, id), created by schema version 2; the primary key's for id.
std::string index_of(const FieldInfo& f);

// SELECT of one run with its documents, by id (one parameter).
std::string get_run_sql();

}  // namespace eelab::db::detail
