#pragma once
// The result store as the rest of eelab sees it: runs (with their documents, tags, samples and
// live progress), sweeps and their reports, and the list query. Two backends stand behind it:
// SQLite, embedded, one process (db/sqlite_store.hpp), and PostgreSQL, shared by a lab
// (db/postgres_store.hpp); db/open_store.hpp picks one from `--db`. The server, the sweeps and
// the CLI depend on this interface only.
//
// The contract every backend keeps (tests/db/store_contract_test.cpp runs on both):
// - every method may be called from any thread;
// - a write's future resolves once the write is committed (durable), and a read after that sees
//   it; a read never waits for a queued write;
// - errors are those of db/errors.hpp: InputError (ValidationError, QueryError) for bad input,
//   NotFoundError, ConflictError, IdempotencyConflict, and DatabaseError when the store cannot
//   take a write now (nothing of that write is then committed);
// - a finished run whose record cannot be written reads `failed` with the cause at once, and the
//   store keeps trying to write that (see db/sqlite_store.hpp for the steps).

#include <chrono>
#include <cstdint>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "db/errors.hpp"
#include "db/records.hpp"
#include "db/run_query.hpp"
#include "db/store_events.hpp"

namespace eelab::db {

struct CancelledCounts {
  std::int64_t runs = 0, sweeps = 0;
};

class Store {
 public:
  virtual ~Store() = default;

  // --- runs -------------------------------------------------------------------------------
  // A new run, status queued, with a fresh time-ordered id; create_run waits for the commit.
  // IdempotencyConflict (with the existing run) when the key is taken, ValidationError on bad
  // input, NotFoundError when sweep_id names no sweep.
  virtual std::future<RunRecord> submit_run(NewRun run) = 0;
  RunRecord create_run(NewRun run) { return submit_run(std::move(run)).get(); }
  // queued -> running. ConflictError if the run is not queued, NotFoundError if there is none.
  virtual std::future<void> mark_running(const std::string& id, Timestamp started_at) = 0;
  std::future<void> mark_running(const std::string& id) { return mark_running(id, std::chrono::system_clock::now()); }
  // queued|running -> a terminal state, with the result document, its summary and the samples.
  virtual std::future<void> finish_run(const std::string& id, FinishRun finish) = 0;
  // In memory only; returned with the run by get_run()/list_runs() until it finishes.
  virtual void update_progress(const std::string& id, const RunProgress& progress) = 0;

  virtual std::optional<RunRecord> get_run(const std::string& id) const = 0;
  virtual RunPage list_runs(const RunQuery& query) const = 0;  // QueryError on bad input
  // A number that changes whenever a committed write (of this process or any other) could change
  // what list_runs() returns, for caching pages: a page read after the number was taken may be
  // kept under it. It may also change when nothing did. nullopt when the backend has no cheap one
  // (then nothing may be cached). What is only in memory (the progress of running runs, a failure
  // not yet written) is not covered: pages holding queued or running runs must not be kept.
  virtual std::optional<std::uint64_t> list_version() const { return std::nullopt; }
  virtual std::optional<SampleTable> get_samples(const std::string& id) const = 0;
  // Replaces the tags and/or the note; returns the run as committed. NotFoundError if none.
  virtual RunRecord patch_run(const std::string& id, const RunPatch& patch) = 0;
  // Purges the run with its documents, tags and samples. False if there was none.
  virtual bool delete_run(const std::string& id) = 0;
  // At startup: every run and sweep left queued or running (by a crash, a SIGTERM...) becomes
  // cancelled.
  virtual CancelledCounts mark_unfinished_as_cancelled(Timestamp now) = 0;
  CancelledCounts mark_unfinished_as_cancelled() {
    return mark_unfinished_as_cancelled(std::chrono::system_clock::now());
  }

  // --- sweeps -----------------------------------------------------------------------------
  virtual SweepRecord create_sweep(NewSweep sweep) = 0;
  virtual std::future<void> update_sweep(const std::string& id, SweepUpdate update) = 0;
  virtual std::optional<SweepRecord> get_sweep(const std::string& id) const = 0;
  virtual std::vector<SweepRecord> list_sweeps(std::size_t limit) const = 0;  // newest first
  std::vector<SweepRecord> list_sweeps() const { return list_sweeps(100); }
  // A sweep's report (a JSON document, e.g. the paper study's), replacing any earlier one.
  // ValidationError when it is not JSON, NotFoundError when there is no such sweep.
  virtual std::future<void> put_sweep_report(const std::string& id, std::string report_json) = 0;
  virtual std::optional<std::string> get_sweep_report(const std::string& id) const = 0;

  // --- events -----------------------------------------------------------------------------
  // `listener` hears of every committed status change of a run (queued, running, terminal) and
  // every change of a sweep's status or counts, this process's and, on a shared database,
  // every other process's (db/store_events.hpp). Drop the token to unsubscribe, before the store.
  virtual std::shared_ptr<void> subscribe(StoreListener listener) = 0;

  // --- maintenance ------------------------------------------------------------------------
  // The backend's own consistency checks; the problems found go to `problems`.
  virtual bool integrity_check(std::vector<std::string>* problems = nullptr) const = 0;
  virtual void flush() = 0;  // returns once every write queued before the call is committed
  // For logs: "SQLite eelab.db", "PostgreSQL postgresql://user@host:5432/db" (no password).
  virtual std::string describe() const = 0;
};

}  // namespace eelab::db
