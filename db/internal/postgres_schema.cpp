#include "db/internal/postgres_schema.hpp"

#include <pqxx/pqxx>
#include <string>
#include <vector>

#include "db/errors.hpp"

namespace eelab::db::detail {

namespace {

// Version 1: the tables and the list indexes, as SQLite's versions 1, 2 and 4 (the free-text
// filter needs no table here: it is ILIKE on the note and the tags). Times are ISO 8601 text
// ("2024-05-01T12:34:56.789Z"), which sorts as time; compared text is COLLATE "C" (bytes, as
// SQLite's BINARY). owner_key: the advisory lock key of the process that created the row.
constexpr const char* kV1 = R"sql(
CREATE TABLE sweeps (
  id         text COLLATE "C" PRIMARY KEY,
  created_at text COLLATE "C" NOT NULL,
  updated_at text COLLATE "C" NOT NULL,
  status     text NOT NULL CHECK (status IN ('queued','running','completed','cancelled','failed')),
  spec       text NOT NULL CHECK (spec::jsonb IS NOT NULL),
  total      bigint NOT NULL CHECK (total >= 0),
  done       bigint NOT NULL DEFAULT 0 CHECK (done >= 0),
  failed     bigint NOT NULL DEFAULT 0 CHECK (failed >= 0),
  message    text NOT NULL DEFAULT '',
  owner_key  bigint
);
CREATE TABLE sweep_reports (
  sweep_id text COLLATE "C" PRIMARY KEY REFERENCES sweeps(id) ON DELETE CASCADE,
  report   text NOT NULL CHECK (report::jsonb IS NOT NULL)
);
CREATE TABLE runs (
  id              text COLLATE "C" PRIMARY KEY,
  robot           text COLLATE "C" NOT NULL CHECK (robot IN ('snake','rov')),
  status          text COLLATE "C" NOT NULL
                  CHECK (status IN ('queued','running','completed','time_limit','diverged','cancelled','failed')),
  created_at      text COLLATE "C" NOT NULL,
  started_at      text COLLATE "C",
  finished_at     text COLLATE "C",
  version         text NOT NULL,
  request_hash    text NOT NULL,
  idempotency_key text UNIQUE,
  sweep_id        text COLLATE "C" REFERENCES sweeps(id) ON DELETE SET NULL,
  tags            text NOT NULL DEFAULT '[]' CHECK (jsonb_typeof(tags::jsonb) = 'array'),
  note            text NOT NULL DEFAULT '',
  message         text NOT NULL DEFAULT '',
  owner_key       bigint,
  links           bigint,
  pattern         text COLLATE "C",
  alpha_deg       double precision,
  omega_deg_s     double precision,
  delta_deg       double precision,
  gamma_deg       double precision,
  tau_x_n         double precision,
  solver_method   text COLLATE "C",
  rtol            double precision,
  distance_m      double precision,
  time_s          double precision,
  energy_j        double precision,
  cot             double precision,
  mean_power_w    double precision,
  mean_speed_m_s  double precision,
  energy_balance_residual double precision
);
-- The documents byte for byte as given (text), the result also as jsonb for SQL queries.
CREATE TABLE run_documents (
  run_id             text COLLATE "C" PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
  request            text NOT NULL,
  normalized_request text NOT NULL,
  result             text,
  result_doc         jsonb GENERATED ALWAYS AS (result::jsonb) STORED
);
CREATE TABLE run_tags (
  tag    text COLLATE "C" NOT NULL,
  run_id text COLLATE "C" NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  PRIMARY KEY (tag, run_id)
);
CREATE INDEX run_tags_by_run ON run_tags(run_id);
-- The time series as row-major little-endian binary64 doubles.
CREATE TABLE samples (
  run_id    text COLLATE "C" PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
  columns   text NOT NULL CHECK (json_typeof(columns::json) = 'array'),
  row_count bigint NOT NULL CHECK (row_count >= 0),
  data      bytea NOT NULL CHECK (length(data) = 8 * row_count * json_array_length(columns::json))
);
CREATE INDEX runs_by_created_at  ON runs(created_at, id);
CREATE INDEX runs_by_robot       ON runs(robot, created_at, id);
CREATE INDEX runs_by_status      ON runs(status, created_at, id);
CREATE INDEX runs_by_sweep       ON runs(sweep_id, created_at, id);
CREATE INDEX runs_by_pattern     ON runs(pattern, created_at, id);
CREATE INDEX runs_by_solver      ON runs(solver_method, created_at, id);
CREATE INDEX runs_by_owner       ON runs(owner_key) WHERE status IN ('queued', 'running');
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
CREATE INDEX sweeps_by_owner ON sweeps(owner_key) WHERE status IN ('queued', 'running');
)sql";

// Version 2: the shared queue of `eelab worker` (db/job_queue.hpp). runner: 'server' (the
// process that created the run runs it) or 'pool' (a worker claims it); attempts: claims so far.
constexpr const char* kV2 = R"sql(
ALTER TABLE runs ADD COLUMN runner text NOT NULL DEFAULT 'server' CHECK (runner IN ('server','pool'));
ALTER TABLE runs ADD COLUMN attempts integer NOT NULL DEFAULT 0 CHECK (attempts >= 0);
CREATE INDEX runs_pool_queue ON runs(created_at, id) WHERE status = 'queued' AND runner = 'pool';
)sql";

// Version 3: the robot is any registered robot type's name (issue 12; the registry in sim/ and
// api/ validates it at the API): text, not empty, at most 64 bytes, no fixed list.
constexpr const char* kV3 = R"sql(
ALTER TABLE runs DROP CONSTRAINT runs_robot_check;
ALTER TABLE runs ADD CONSTRAINT runs_robot_name CHECK (octet_length(robot) BETWEEN 1 AND 64);
)sql";

// Version 4: store events (db/store_events.hpp). Every change of a run's status (an insert
// included) and of a sweep's status or counts notifies eelab_events with a JSON payload, in the
// transaction that makes it: delivered to the listeners when it commits, never for a rollback.
// Triggers, so that every writer (servers, workers, `eelab sweep`, a later version) notifies.
constexpr const char* kV4 = R"sql(
CREATE FUNCTION eelab_notify_run() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  PERFORM pg_notify('eelab_events', json_build_object('kind', 'run', 'id', NEW.id, 'status', NEW.status)::text);
  RETURN NULL;
END $$;
CREATE FUNCTION eelab_notify_sweep() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  PERFORM pg_notify('eelab_events', json_build_object('kind', 'sweep', 'id', NEW.id, 'status', NEW.status)::text);
  RETURN NULL;
END $$;
CREATE TRIGGER runs_notify_insert AFTER INSERT ON runs FOR EACH ROW EXECUTE FUNCTION eelab_notify_run();
CREATE TRIGGER runs_notify_status AFTER UPDATE OF status ON runs FOR EACH ROW
  WHEN (OLD.status IS DISTINCT FROM NEW.status) EXECUTE FUNCTION eelab_notify_run();
CREATE TRIGGER sweeps_notify AFTER UPDATE ON sweeps FOR EACH ROW
  WHEN ((OLD.status, OLD.done, OLD.failed) IS DISTINCT FROM (NEW.status, NEW.done, NEW.failed))
  EXECUTE FUNCTION eelab_notify_sweep();
)sql";

const std::vector<const char*>& migrations() {
  static const std::vector<const char*> m = {kV1, kV2, kV3, kV4};
  return m;
}

constexpr long long kMigrationLock = 0x65656c6162;  // "eelab": serializes migrations

}  // namespace

int postgres_latest_schema_version() { return static_cast<int>(migrations().size()); }

int postgres_migrate(pqxx::connection& c) {
  const int latest = postgres_latest_schema_version();
  int version = 0;
  for (;;) {
    pqxx::work tx(c);
    tx.exec_params("SELECT pg_advisory_xact_lock($1)", kMigrationLock);
    const bool has_schema = tx.exec("SELECT to_regclass('eelab_schema') IS NOT NULL")[0][0].as<bool>();
    if (!has_schema) {
      if (tx.exec("SELECT to_regclass('runs') IS NOT NULL")[0][0].as<bool>())
        throw OpenError(OpenError::Reason::foreign_database, c.dbname(),
                        "the database has a table \"runs\" but no eelab_schema: not an eelab store");
      tx.exec("CREATE TABLE eelab_schema (version integer NOT NULL)");
      tx.exec("INSERT INTO eelab_schema VALUES (0)");
      version = 0;
    } else {
      version = tx.exec("SELECT version FROM eelab_schema")[0][0].as<int>();
    }
    if (version > latest)
      throw OpenError(
          OpenError::Reason::schema_too_new, c.dbname(),
          "schema version " + std::to_string(version) + " is newer than this eelab's " + std::to_string(latest));
    if (version == latest) {
      tx.commit();
      return version;
    }
    tx.exec(migrations()[static_cast<std::size_t>(version)]);
    tx.exec_params("UPDATE eelab_schema SET version = $1", version + 1);
    tx.commit();
  }
}

}  // namespace eelab::db::detail
