#pragma once
// The PostgreSQL backend of the result store (db/store.hpp; docs/database.md): one database
// shared by a lab, several eelab processes at once. libpqxx on a small connection pool; every
// write is one transaction, committed before its future resolves (PostgreSQL's own durability:
// synchronous_commit as the server is configured).
//
// Same schema semantics as SQLite (its own forward migrations in eelab_schema): runs with their
// summary columns, run_documents (request, normalized request and result as text, byte for byte
// as given, with the result also as jsonb for SQL queries), run_tags, samples as bytea
// (little-endian binary64, bit-exact), sweeps and sweep_reports. Text that sorts or compares is
// COLLATE "C", so pages and cursors order as SQLite's BINARY does. The free-text filter `q` is
// ILIKE on the note and on each tag.
//
// Ownership: every process that opens the store takes a session-level advisory lock on a random
// key of its own and writes that key into the runs and sweeps it creates. At startup,
// mark_unfinished_as_cancelled() cancels only the unfinished runs and sweeps whose owner's lock
// is free (that process has ended, kill -9 included: the lock goes with its connection), never
// those of another live server on the same database.
//
// A finished run whose record cannot be written: as SQLite (db/sqlite_store.hpp), the run is
// recorded `failed` with the cause in its place; if even that fails, the failure is kept in
// memory, shown by reads, and retried every retry_interval.

#include <chrono>
#include <memory>
#include <string>

#include "db/job_queue.hpp"
#include "db/store.hpp"

namespace eelab::db {

struct PostgresOptions {
  std::size_t max_connections = 8;                  // the pool's size
  std::chrono::milliseconds acquire_timeout{5000};  // waiting for a pooled connection (then busy)
  std::chrono::milliseconds retry_interval{1000};   // retries of unrecorded failures
};

class PostgresStore final : public Store, public JobQueue {
 public:
  // Connects to `url` (postgresql://user[:password]@host[:port]/dbname[?…]), migrates the schema
  // forward and takes this process's owner lock. Throws OpenError (connect, schema_too_new,
  // foreign_database) when the database cannot be used.
  static std::unique_ptr<PostgresStore> open(const std::string& url, PostgresOptions options = {});
  ~PostgresStore() override;
  PostgresStore(const PostgresStore&) = delete;
  PostgresStore& operator=(const PostgresStore&) = delete;

  using Store::list_sweeps;
  using Store::mark_running;
  using Store::mark_unfinished_as_cancelled;
  std::future<RunRecord> submit_run(NewRun run) override;
  std::future<void> mark_running(const std::string& id, Timestamp started_at) override;
  std::future<void> finish_run(const std::string& id, FinishRun finish) override;
  void update_progress(const std::string& id, const RunProgress& progress) override;
  std::optional<RunRecord> get_run(const std::string& id) const override;
  RunPage list_runs(const RunQuery& query) const override;
  std::optional<SampleTable> get_samples(const std::string& id) const override;
  RunRecord patch_run(const std::string& id, const RunPatch& patch) override;
  bool delete_run(const std::string& id) override;
  CancelledCounts mark_unfinished_as_cancelled(Timestamp now) override;
  SweepRecord create_sweep(NewSweep sweep) override;
  std::future<void> update_sweep(const std::string& id, SweepUpdate update) override;
  std::optional<SweepRecord> get_sweep(const std::string& id) const override;
  std::vector<SweepRecord> list_sweeps(std::size_t limit) const override;
  std::future<void> put_sweep_report(const std::string& id, std::string report_json) override;
  std::optional<std::string> get_sweep_report(const std::string& id) const override;
  // Foreign keys and the samples' sizes against their row counts.
  bool integrity_check(std::vector<std::string>* problems = nullptr) const override;
  void flush() override {}  // every write is committed before its future resolves
  std::string describe() const override;
  // Through LISTEN/NOTIFY on a connection of its own (db/internal/postgres_listener.hpp): every
  // process's committed changes, this one's included, a few milliseconds after their commit.
  std::shared_ptr<void> subscribe(StoreListener listener) override;

  // The shared queue (db/job_queue.hpp).
  Store& store() override { return *this; }
  std::optional<ClaimedRun> claim_run() override;
  bool is_cancelled(const std::string& id) override;
  std::int64_t requeue_orphans() override;

  int schema_version() const;
  static int latest_schema_version();

 private:
  struct Impl;
  explicit PostgresStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace eelab::db
