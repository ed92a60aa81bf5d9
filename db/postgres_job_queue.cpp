// The shared queue of `eelab worker` on the PostgreSQL store (db/job_queue.hpp): claiming a
// queued run (FOR UPDATE SKIP LOCKED), asking whether it was cancelled, and re-queueing (once)
// or failing the runs of a worker that died (its advisory lock is free).
#include "db/postgres_store.hpp"

#include <chrono>
#include <pqxx/pqxx>

#include "db/internal/postgres_rows.hpp"
#include "db/internal/postgres_store_impl.hpp"

namespace eelab::db {

using detail::pg::Params;

std::optional<ClaimedRun> PostgresStore::claim_run() {
  const std::string now = format_utc(std::chrono::system_clock::now());
  return impl_->transact([&](pqxx::work& tx) -> std::optional<ClaimedRun> {
    const auto rows =
        Params()
            .add(now)
            .add(impl_->owner_key)
            .exec(
                tx,
                "UPDATE runs r SET status = 'running', started_at = $1, owner_key = $2, attempts = r.attempts + 1 "
                "WHERE r.id = (SELECT q.id FROM runs q WHERE q.status = 'queued' AND q.runner = 'pool' "
                "ORDER BY q.created_at, q.id FOR UPDATE SKIP LOCKED LIMIT 1) "
                "RETURNING r.id, r.attempts, (SELECT d.normalized_request FROM run_documents d WHERE d.run_id = r.id)");
    if (rows.empty()) return std::nullopt;
    ClaimedRun c;
    c.id = rows[0][0].c_str();
    c.attempt = rows[0][1].as<int>();
    c.normalized_request_json = rows[0][2].c_str();
    return c;
  });
}

bool PostgresStore::is_cancelled(const std::string& id) {
  return impl_->read([&](pqxx::work& tx) {
    const auto rows = Params().add(id).exec(tx, "SELECT status FROM runs WHERE id = $1");
    return rows.empty() || std::string(rows[0][0].c_str()) == "cancelled";
  });
}

std::int64_t PostgresStore::requeue_orphans() {
  const std::string now = format_utc(std::chrono::system_clock::now());
  return impl_->transact([&](pqxx::work& tx) {
    std::int64_t n = 0;
    for (const auto& row :
         tx.exec("SELECT DISTINCT owner_key FROM runs WHERE status = 'running' AND runner = 'pool'")) {
      if (row[0].is_null()) continue;
      const auto key = row[0].as<std::int64_t>();
      if (key == impl_->owner_key) continue;
      if (!tx.exec_params1("SELECT pg_try_advisory_xact_lock($1)", key)[0].as<bool>()) continue;  // alive
      n += static_cast<std::int64_t>(
          Params()
              .add(key)
              .exec(tx,
                    "UPDATE runs SET status = 'queued', started_at = NULL, owner_key = NULL "
                    "WHERE status = 'running' AND runner = 'pool' AND owner_key = $1 AND attempts < 2 "
                    "RETURNING id")
              .size());
      const auto failed = Params()
                              .add(now)
                              .add("failed: its worker ended while running it, on both attempts")
                              .add(key)
                              .exec(tx,
                                    "UPDATE runs SET status = 'failed', finished_at = $1, message = $2 "
                                    "WHERE status = 'running' AND runner = 'pool' AND owner_key = $3 RETURNING id");
      for (const auto& f : failed) Impl::count_in_sweep(tx, f[0].c_str(), "failed", now);
      n += static_cast<std::int64_t>(failed.size());
    }
    return n;
  });
}

}  // namespace eelab::db
