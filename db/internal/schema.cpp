#include "db/internal/schema.hpp"

namespace eelab::db::detail {

namespace {

// Version 1: the tables. Documents live beside the summary rows (run_documents), so that the
// rows that list queries scan stay small (see docs/database.md).
constexpr const char* kSchemaV1 = R"sql(
PRAGMA application_id = 1162169410;

CREATE TABLE sweeps (
  id         TEXT PRIMARY KEY,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  status     TEXT NOT NULL CHECK (status IN ('queued','running','completed','cancelled','failed')),
  spec       TEXT NOT NULL CHECK (json_valid(spec)),
  total      INTEGER NOT NULL CHECK (total >= 0),
  done       INTEGER NOT NULL DEFAULT 0 CHECK (done >= 0),
  failed     INTEGER NOT NULL DEFAULT 0 CHECK (failed >= 0)
);

CREATE TABLE runs (
  id              TEXT PRIMARY KEY,
  robot           TEXT NOT NULL CHECK (robot IN ('snake','rov')),
  status          TEXT NOT NULL
                  CHECK (status IN ('queued','running','completed','time_limit','diverged','cancelled','failed')),
  created_at      TEXT NOT NULL,
  started_at      TEXT,
  finished_at     TEXT,
  version         TEXT NOT NULL,
  request_hash    TEXT NOT NULL,
  idempotency_key TEXT UNIQUE,
  sweep_id        TEXT REFERENCES sweeps(id) ON DELETE SET NULL,
  tags            TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(tags) AND json_type(tags) = 'array'),
  note            TEXT NOT NULL DEFAULT '',
  message         TEXT NOT NULL DEFAULT '',
  -- summary of the normalized request
  links           INTEGER,
  pattern         TEXT,
  alpha_deg       REAL,
  omega_deg_s     REAL,
  delta_deg       REAL,
  gamma_deg       REAL,
  tau_x_n         REAL,
  solver_method   TEXT,
  rtol            REAL,
  -- summary of the result
  distance_m      REAL,
  time_s          REAL,
  energy_j        REAL,
  cot             REAL,
  mean_power_w    REAL,
  mean_speed_m_s  REAL,
  energy_balance_residual REAL
);

CREATE TABLE run_documents (
  run_id             TEXT PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
  request            TEXT NOT NULL,  -- as the client sent it
  normalized_request TEXT NOT NULL,
  result             TEXT            -- NULL until the run finishes
);

-- Columns in primary-key order: SQLite 3.40's quick_check misreports NULLs in a WITHOUT ROWID
-- table whose key columns are declared in another order.
CREATE TABLE run_tags (
  tag    TEXT NOT NULL,
  run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  PRIMARY KEY (tag, run_id)
) WITHOUT ROWID;
CREATE INDEX run_tags_by_run ON run_tags(run_id);

-- One row per run: the time series as row-major little-endian binary64 doubles.
CREATE TABLE samples (
  run_id    TEXT PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
  columns   TEXT NOT NULL CHECK (json_valid(columns)),
  row_count INTEGER NOT NULL CHECK (row_count >= 0),
  data      BLOB NOT NULL CHECK (length(data) = 8 * row_count * json_array_length(columns))
);
)sql";

// Version 2: the indexes of list_runs. Each sortable field has (field, id) for keyset pages;
// the equality filters have (filter, created_at, id) for the default sort.
constexpr const char* kSchemaV2 = R"sql(
CREATE INDEX runs_by_created_at  ON runs(created_at, id);
CREATE INDEX runs_by_robot       ON runs(robot, created_at, id);
CREATE INDEX runs_by_status      ON runs(status, created_at, id);
CREATE INDEX runs_by_sweep       ON runs(sweep_id, created_at, id);
CREATE INDEX runs_by_pattern     ON runs(pattern, created_at, id);
CREATE INDEX runs_by_solver      ON runs(solver_method, created_at, id);
CREATE INDEX runs_by_started_at  ON runs(started_at, id);
CREATE INDEX runs_by_finished_at ON runs(finished_at, id);
CREATE INDEX runs_by_links       ON runs(links, id);
CREATE INDEX runs_by_alpha_deg   ON runs(alpha_deg, id);
CREATE INDEX runs_by_omega_deg_s ON runs(omega_deg_s, id);
CREATE INDEX runs_by_delta_deg   ON runs(delta_deg, id);
CREATE INDEX runs_by_gamma_deg   ON runs(gamma_deg, id);
CREATE INDEX runs_by_tau_x_n     ON runs(tau_x_n, id);
CREATE INDEX runs_by_rtol        ON runs(rtol, id);
CREATE INDEX runs_by_distance_m  ON runs(distance_m, id);
CREATE INDEX runs_by_time_s      ON runs(time_s, id);
CREATE INDEX runs_by_energy_j    ON runs(energy_j, id);
CREATE INDEX runs_by_cot         ON runs(cot, id);
CREATE INDEX runs_by_mean_power_w   ON runs(mean_power_w, id);
CREATE INDEX runs_by_mean_speed_m_s ON runs(mean_speed_m_s, id);
CREATE INDEX runs_by_energy_balance_residual ON runs(energy_balance_residual, id);
CREATE INDEX sweeps_by_created_at ON sweeps(created_at, id);
)sql";

// Version 3: free text. runs.seq is a stable integer key (the implicit rowid of a table with a
// TEXT primary key may change in VACUUM) that is also the rowid of run_text, a trigram FTS5
// index over the note and the tags (one per line). Triggers keep it in step with runs.
constexpr const char* kSchemaV3 = R"sql(
ALTER TABLE runs ADD COLUMN seq INTEGER;
UPDATE runs SET seq = rowid;
CREATE UNIQUE INDEX runs_by_seq ON runs(seq);
CREATE VIRTUAL TABLE run_text USING fts5(text, tokenize = 'trigram');
INSERT INTO run_text (rowid, text)
  SELECT seq, note || char(10) || coalesce((SELECT group_concat(value, char(10)) FROM json_each(runs.tags)), '')
  FROM runs;
CREATE TRIGGER runs_text_insert AFTER INSERT ON runs BEGIN
  INSERT INTO run_text (rowid, text)
  VALUES (new.seq, new.note || char(10) || coalesce((SELECT group_concat(value, char(10)) FROM json_each(new.tags)), ''));
END;
CREATE TRIGGER runs_text_update AFTER UPDATE OF note, tags ON runs BEGIN
  DELETE FROM run_text WHERE rowid = old.seq;
  INSERT INTO run_text (rowid, text)
  VALUES (new.seq, new.note || char(10) || coalesce((SELECT group_concat(value, char(10)) FROM json_each(new.tags)), ''));
END;
CREATE TRIGGER runs_text_delete AFTER DELETE ON runs BEGIN
  DELETE FROM run_text WHERE rowid = old.seq;
END;
)sql";

// Version 4: a sweep's message (why it failed or stopped), and its report (the paper study's
// JSON report, written once when it completes) beside the sweeps rows, like run_documents
// beside runs, so that listing sweeps stays small.
constexpr const char* kSchemaV4 = R"sql(
ALTER TABLE sweeps ADD COLUMN message TEXT NOT NULL DEFAULT '';
CREATE TABLE sweep_reports (
  sweep_id TEXT PRIMARY KEY REFERENCES sweeps(id) ON DELETE CASCADE,
  report   TEXT NOT NULL CHECK (json_valid(report))
);
)sql";

// Version 5: the robot is any registered robot type's name (issue 12): the list of robots lives
// in the registry (sim/, api/), which validates it at the API; the store keeps it as text, not
// empty and at most 64 bytes (db/summary.cpp). SQLite cannot drop a CHECK in place: the
// table's definition is edited in sqlite_schema, which the SQLite manual (ALTER TABLE, "making
// other kinds of table schema changes") allows for removing CHECK constraints; the new CHECK
// holds for every stored row ('snake', 'rov'). migrate() then bumps schema_version (other
// connections reload the schema), ends with writable_schema = RESET (this one reloads it: OFF
// alone would keep the old CHECK compiled in the migrating connection, the store's writer) and
// runs quick_check before it commits (Migration::edits_schema).
constexpr const char* kSchemaV5 = R"sql(
PRAGMA writable_schema = ON;
UPDATE sqlite_schema
   SET sql = replace(sql, 'robot           TEXT NOT NULL CHECK (robot IN (''snake'',''rov'')),',
                          'robot           TEXT NOT NULL CHECK (length(robot) BETWEEN 1 AND 64),')
 WHERE type = 'table' AND name = 'runs';
)sql";

std::int64_t int_of(const sql::Value& v) { return v.index() == 1 ? std::get<std::int64_t>(v) : 0; }

}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> kSteps = {
      {1, "tables: sweeps, runs, run_documents, run_tags, samples", kSchemaV1},
      {2, "indexes for list_runs", kSchemaV2},
      {3, "free text: runs.seq and the trigram index run_text", kSchemaV3},
      {4, "sweeps.message and the sweep reports (sweep_reports)", kSchemaV4},
      {5, "runs.robot: any robot name (1 to 64 bytes), no fixed list", kSchemaV5, true},
  };
  return kSteps;
}

int latest_schema_version() { return migrations().back().version; }

int inspect_database(sql::Connection& conn, const std::string& path, bool verify) {
  using R = OpenError::Reason;
  std::int64_t tables = 0, version = 0, app_id = 0;
  try {
    // Reading the schema reads (and checks) the header and page 1; nothing is written.
    tables = int_of(sql::query_value(conn, "SELECT count(*) FROM sqlite_schema"));
    version = int_of(sql::query_value(conn, "PRAGMA user_version"));
    app_id = int_of(sql::query_value(conn, "PRAGMA application_id"));
  } catch (const DatabaseError& e) {
    switch (e.code() & 0xff) {
      case SQLITE_NOTADB:
        throw OpenError(R::not_a_database, path, "the file is not an SQLite database; it was left untouched");
      case SQLITE_CORRUPT:
        throw OpenError(
            R::corrupt, path,
            std::string("the database is corrupt (") + e.what() + "); it was left untouched: restore a backup");
      default: throw OpenError(R::io, path, e.what());
    }
  }
  if (app_id != 0 && app_id != kApplicationId)
    throw OpenError(R::foreign_database, path,
                    "the file is an SQLite database of another application (application_id " + std::to_string(app_id) +
                        "); it was left untouched");
  if (app_id == 0 && tables > 0)
    throw OpenError(R::foreign_database, path,
                    "the file is an SQLite database with tables that is not an eelab run store; it was left untouched");
  if (version > latest_schema_version())
    throw OpenError(R::schema_too_new, path,
                    "its schema version is " + std::to_string(version) + ", newer than the " +
                        std::to_string(latest_schema_version()) +
                        " this eelab understands: it was written by a newer eelab; upgrade eelab (the file was "
                        "left untouched)");
  if (verify && tables > 0) {
    std::vector<std::string> problems;
    try {
      problems = sql::query_texts(conn, "PRAGMA quick_check(5)");
    } catch (const DatabaseError& e) {
      problems = {e.what()};
    }
    if (problems.size() != 1 || problems[0] != "ok") {
      std::string detail;
      for (const auto& p : problems) detail += (detail.empty() ? "" : "; ") + p;
      throw OpenError(R::corrupt, path,
                      "the database is corrupt (quick_check: " + detail + "); it was left untouched: restore a backup");
    }
  }
  return static_cast<int>(version);
}

void migrate(sql::Connection& conn, int target) {
  for (const auto& step : migrations()) {
    if (step.version > target) break;
    sql::Transaction tx(conn, sql::Transaction::Mode::immediate);
    // Read inside the write lock: another process may have migrated in the meantime.
    const auto current = int_of(sql::query_value(conn, "PRAGMA user_version"));
    if (current >= step.version) continue;  // tx rolls back (nothing done)
    if (current != step.version - 1)
      throw DatabaseError(SQLITE_ERROR, "schema version " + std::to_string(current) + " cannot be migrated to " +
                                            std::to_string(step.version));
    const auto cookie = int_of(sql::query_value(conn, "PRAGMA schema_version"));
    conn.exec(step.sql);
    if (step.edits_schema) {
      conn.exec(("PRAGMA schema_version = " + std::to_string(cookie + 1)).c_str());
      conn.exec("PRAGMA writable_schema = RESET");
      const auto check = sql::query_texts(conn, "PRAGMA quick_check(5)");
      if (check.size() != 1 || check[0] != "ok")
        throw DatabaseError(SQLITE_CORRUPT, "schema step " + std::to_string(step.version) +
                                                " left a bad schema: " + (check.empty() ? std::string("?") : check[0]));
    }
    conn.exec(("PRAGMA user_version = " + std::to_string(step.version)).c_str());
    tx.commit();
  }
}

}  // namespace eelab::db::detail
