#pragma once
// The SQLite backend of the result store (db/store.hpp; see docs/database.md): one file, one
// process, embedded.
//
// Threads: every method may be called from any thread. Writes go to one writer thread that
// owns the write connection, through a bounded queue (a caller blocks while it is full); the
// writer commits a transaction per batch of queued writes, and a write's future resolves only
// once its batch is committed (with synchronous=FULL: on disk). Reads use a small pool of
// their own connections and never wait for the writer (WAL). A read sees every write whose
// future has resolved; a write still queued may not be visible yet.
//
// Errors: see db/errors.hpp. A write that fails leaves the rest of its batch unaffected (each
// write runs in its own savepoint) and delivers its exception through its future. A batch whose
// BEGIN or COMMIT fails (busy past busy_timeout, disk full, I/O error) fails every write in it;
// nothing committed before is touched.
//
// A finished run's record that cannot be written (finish_run; see docs/reliability.md):
//   1. the full record (result, summary, samples) fails with a DatabaseError: in the same
//      transaction the run is recorded `failed` without result or samples, with the message
//      "failed: the run ended <status> but its result could not be stored: <cause> (<SQLite's
//      error>)"; the future delivers the DatabaseError (the result is lost, the run is not);
//   2. when even that cannot be written (the whole batch fails: lock held, disk full at COMMIT,
//      read-only file system), the failure is kept in memory: get_run()/list_runs() show the
//      run with that status and message at once (list filters see the stored state), and the
//      writer retries writing it every retry_interval until the store takes it;
//   3. if the process ends before that, the run is left queued/running in the file and the next
//      start's mark_unfinished_as_cancelled() makes it `cancelled`, as for a crash.
//
// One process at a time: open() takes an exclusive flock() on the side file "<path>.lock"
// (StoreOptions::exclusive), held until the store is destroyed or the process dies; a second
// open while it is held throws OpenError(locked) before the database file is opened.

#include <chrono>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "db/store.hpp"

namespace eelab::db {

enum class Durability {
  full,    // PRAGMA synchronous=FULL: a committed write survives a crash and a power loss
  normal,  // PRAGMA synchronous=NORMAL: survives a process crash; a power loss may lose the last commits
};

struct StoreOptions {
  bool create = true;  // create the file if missing
  Durability durability = Durability::full;
  std::chrono::milliseconds busy_timeout{5000};
  std::size_t queue_capacity = 1024;               // queued writes before callers block
  std::size_t max_batch = 256;                     // writes per transaction at most
  std::size_t max_readers = 4;                     // reader connections at most (opened on demand)
  bool verify_on_open = true;                      // PRAGMA quick_check on an existing database
  bool exclusive = true;                           // flock() "<path>.lock": one process per store
  std::int64_t max_page_count = 0;                 // PRAGMA max_page_count of the writer (0: SQLite's default)
  int max_value_bytes = 0;                         // SQLITE_LIMIT_LENGTH of the writer (0: SQLite's default)
  std::chrono::milliseconds retry_interval{1000};  // retries of unrecorded failures (see above)
};

struct WriterStats {
  std::uint64_t writes = 0;         // writes executed (succeeded or failed)
  std::uint64_t failed_writes = 0;  // writes whose future holds an exception
  std::uint64_t batches = 0;        // transactions committed
  std::size_t queued = 0;           // writes waiting now
  std::size_t unrecorded = 0;       // finished runs whose failure is not written yet (see above)
  std::uint64_t lost_results = 0;   // finish_run calls whose result could not be stored
};

class SqliteStore final : public Store {
 public:
  // Opens (or creates) the store at `path`: checks the file, migrates its schema forward and
  // starts the writer. Throws OpenError when the file cannot be used; the file is then untouched.
  static SqliteStore open(const std::string& path, StoreOptions options = {});

  SqliteStore(SqliteStore&&) noexcept;
  SqliteStore& operator=(SqliteStore&&) noexcept;
  // Drains the queue, commits, stops the writer and closes every connection.
  ~SqliteStore() override;

  // The Store interface (db/store.hpp). finish_run: a DatabaseError when the record could not
  // be written; the run is then recorded failed (at once, or in memory and retried; see the
  // top of this file).
  using Store::list_sweeps;
  using Store::mark_running;
  using Store::mark_unfinished_as_cancelled;
  std::future<RunRecord> submit_run(NewRun run) override;
  std::future<void> mark_running(const std::string& id, Timestamp started_at) override;
  std::future<void> finish_run(const std::string& id, FinishRun finish) override;
  void update_progress(const std::string& id, const RunProgress& progress) override;
  std::optional<RunRecord> get_run(const std::string& id) const override;
  RunPage list_runs(const RunQuery& query) const override;
  std::optional<std::uint64_t> list_version() const override;  // from SQLite's PRAGMA data_version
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
  // PRAGMA integrity_check and foreign_key_check.
  bool integrity_check(std::vector<std::string>* problems = nullptr) const override;
  void flush() override;
  std::string describe() const override { return "SQLite " + path(); }
  // In-process: published on the writer thread after each commit (one process owns the file).
  std::shared_ptr<void> subscribe(StoreListener listener) override;

  // --- SQLite's own -----------------------------------------------------------------------
  void optimize();  // refreshes the planner's statistics (ANALYZE); also done at open and close
  WriterStats writer_stats() const;
  int schema_version() const;
  const std::string& path() const;
  static int latest_schema_version();

 private:
  struct Impl;
  explicit SqliteStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace eelab::db
