#pragma once
// The state of one PostgreSQL store (PostgresStore::Impl), shared by the files that implement it:
// db/postgres_store.cpp (opening, the writes, the shared queue) and db/postgres_store_reads.cpp
// (the reads). It holds the owner connection with its advisory lock, the connection pool
// (db/internal/postgres_pool), the progress of running runs (memory only) and the failures the
// database did not take yet (Unrecorded, UnrecordedSweep), which reads show and a thread of its
// own retries every retry_interval. Internal to db/ (includes libpqxx).

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <pqxx/pqxx>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "db/internal/codec.hpp"
#include "db/internal/postgres_listener.hpp"
#include "db/internal/postgres_pool.hpp"
#include "db/internal/postgres_rows.hpp"
#include "db/postgres_store.hpp"

namespace eelab::db {

namespace detail::pg {

// A finished run whose failure record is not written yet: shown by reads, retried.
struct Unrecorded {
  std::string finished_at, message;
};
struct UnrecordedSweep {
  std::string status, updated_at;
  std::optional<std::string> message;
};

}  // namespace detail::pg

struct PostgresStore::Impl {
  std::string url;
  PostgresOptions options;
  int schema_version = 0;
  detail::IdGenerator ids;
  std::int64_t owner_key = 0;
  std::unique_ptr<pqxx::connection> owner_conn;  // holds pg_advisory_lock(owner_key)

  detail::pg::ConnectionPool pool;

  std::mutex progress_mutex;
  std::unordered_map<std::string, RunProgress> progress;

  std::mutex unrecorded_mutex;
  std::condition_variable retry_wake;
  std::map<std::string, detail::pg::Unrecorded> unrecorded;
  std::map<std::string, detail::pg::UnrecordedSweep> unrecorded_sweeps;
  bool stopping = false;
  std::thread retry_thread;

  // Store::subscribe: the listener starts with the first subscriber (a worker has none).
  EventHub events;
  std::mutex listener_mutex;
  std::unique_ptr<detail::pg::Listener> listener;

  ~Impl() {
    listener.reset();
    {
      std::lock_guard lock(unrecorded_mutex);
      stopping = true;
    }
    retry_wake.notify_all();
    if (retry_thread.joinable()) retry_thread.join();
  }

  // --- connections (db/internal/postgres_pool) ---------------------------------------------
  template <class F>
  auto transact(F fn) {
    return pool.transact(std::move(fn));
  }
  template <class F>
  auto read(F fn) {
    return transact(std::move(fn));  // a read-only use of the same path: one snapshot per call
  }

  // --- memory-only state --------------------------------------------------------------------
  void attach(RunRecord& r) {
    {
      std::lock_guard lock(unrecorded_mutex);
      if (auto it = unrecorded.find(r.id); it != unrecorded.end() && !is_terminal(r.status)) {
        r.status = RunState::failed;
        r.finished_at = it->second.finished_at;
        r.message = it->second.message;
        r.result_json.reset();
        r.sample_rows = 0;
        return;
      }
    }
    if (r.status != RunState::running) return;
    std::lock_guard lock(progress_mutex);
    if (auto it = progress.find(r.id); it != progress.end()) r.progress = it->second;
  }
  void attach(SweepRecord& s) {
    std::lock_guard lock(unrecorded_mutex);
    if (auto it = unrecorded_sweeps.find(s.id);
        it != unrecorded_sweeps.end() && (s.status == SweepState::queued || s.status == SweepState::running)) {
      s.status = parse_sweep_state(it->second.status).value_or(SweepState::failed);
      s.updated_at = it->second.updated_at;
      if (it->second.message) s.message = *it->second.message;
    }
  }
  void drop_progress(const std::string& id) {
    std::lock_guard lock(progress_mutex);
    progress.erase(id);
  }

  // --- writes -------------------------------------------------------------------------------
  // A run recorded `failed` without result, summary or samples; no change once it has finished.
  // A point of a sweep on the shared queue that has ended: counted in its sweep in the
  // transaction that ends it (so exactly once); the sweep completes with its last point.
  static void count_in_sweep(pqxx::work& tx, const std::string& id, const std::string& status, const std::string& at) {
    detail::pg::Params().add(status).add(at).add(id).exec(
        tx,
        "UPDATE sweeps s SET done = s.done + 1, failed = s.failed + CASE WHEN $1 IN ('diverged', 'failed') "
        "THEN 1 ELSE 0 END, updated_at = $2, status = CASE WHEN s.done + 1 >= s.total THEN 'completed' "
        "ELSE 'running' END FROM runs r WHERE r.id = $3 AND r.runner = 'pool' AND s.id = r.sweep_id "
        "AND s.status IN ('queued', 'running')");
  }

  static void write_failure(pqxx::work& tx, const std::string& id, const std::string& finished_at,
                            const std::string& message) {
    const auto r = detail::pg::Params()
                       .add(finished_at)
                       .add(message)
                       .add(id)
                       .exec(tx,
                             "UPDATE runs SET status = 'failed', finished_at = $1, message = $2, distance_m = NULL, "
                             "time_s = NULL, energy_j = NULL, cot = NULL, mean_power_w = NULL, mean_speed_m_s = NULL, "
                             "energy_balance_residual = NULL WHERE id = $3 AND status IN ('queued', 'running') "
                             "RETURNING id");
    if (!r.empty()) count_in_sweep(tx, id, "failed", finished_at);
  }

  void keep_unrecorded(const std::string& id, detail::pg::Unrecorded u) {
    {
      std::lock_guard lock(unrecorded_mutex);
      unrecorded[id] = std::move(u);
    }
    retry_wake.notify_all();
  }

  // The retry thread: writes kept failures once the database takes them.
  void retry_loop() {
    std::unique_lock lock(unrecorded_mutex);
    while (!stopping) {
      retry_wake.wait_for(lock, options.retry_interval, [&] { return stopping; });
      if (stopping) return;
      if (unrecorded.empty() && unrecorded_sweeps.empty()) continue;
      auto runs = unrecorded;
      auto sweeps = unrecorded_sweeps;
      lock.unlock();
      std::vector<std::string> done_runs, done_sweeps;
      for (const auto& entry : runs) {  // (no structured bindings: clang 14 cannot capture them)
        const std::string& id = entry.first;
        const detail::pg::Unrecorded& u = entry.second;
        try {
          transact([&](pqxx::work& tx) { write_failure(tx, id, u.finished_at, u.message); });
          done_runs.push_back(id);
        } catch (const std::exception&) {  // not yet: the next round
        }
      }
      for (const auto& entry : sweeps) {
        const std::string& id = entry.first;
        const detail::pg::UnrecordedSweep& u = entry.second;
        try {
          transact([&](pqxx::work& tx) {
            detail::pg::Params()
                .add(u.status)
                .add(u.message)
                .add(u.updated_at)
                .add(id)
                .exec(tx,
                      "UPDATE sweeps SET status = $1, message = coalesce($2, message), updated_at = $3 "
                      "WHERE id = $4 AND status IN ('queued', 'running')");
          });
          done_sweeps.push_back(id);
        } catch (const std::exception&) {
        }
      }
      lock.lock();
      for (const auto& id : done_runs) unrecorded.erase(id);
      for (const auto& id : done_sweeps) unrecorded_sweeps.erase(id);
    }
  }

  RunRecord load(pqxx::work& tx, const std::string& id) {
    const auto rows = detail::pg::Params().add(id).exec(tx, std::string("SELECT ") + detail::pg::kRunColumns +
                                                                detail::pg::kDocColumns + " FROM runs r" +
                                                                detail::pg::kDocJoin + " WHERE r.id = $1");
    if (rows.empty()) throw NotFoundError("run", id);
    return detail::pg::read_run(rows[0], true);
  }

  [[noreturn]] static void refuse(pqxx::work& tx, const std::string& id, const char* wanted) {
    const auto rows = detail::pg::Params().add(id).exec(tx, "SELECT status FROM runs WHERE id = $1");
    if (rows.empty()) throw NotFoundError("run", id);
    throw ConflictError("run " + id + " is " + std::string(rows[0][0].c_str()) + ", not " + wanted);
  }
};

}  // namespace eelab::db
