// The PostgreSQL store's sweep writes (db/postgres_store.hpp): creating a sweep, counting its
// points, storing its report.
#include "db/postgres_store.hpp"

#include <chrono>
#include <mutex>
#include <pqxx/pqxx>

#include "db/internal/postgres_rows.hpp"
#include "db/internal/postgres_store_impl.hpp"
#include "db/internal/postgres_write.hpp"
#include "db/internal/validation.hpp"

namespace eelab::db {

using detail::parse_document;
using detail::pg::as_future;
using detail::pg::check_no_nul;
using detail::pg::Params;
using detail::pg::ready_void;
using detail::pg::UnrecordedSweep;

SweepRecord PostgresStore::create_sweep(NewSweep in) {
  parse_document("spec", in.spec_json);
  check_no_nul("spec", in.spec_json);
  if (in.total < 0) throw ValidationError("total", std::to_string(in.total), ">= 0");
  SweepRecord rec;
  const Timestamp created = in.created_at.value_or(std::chrono::system_clock::now());
  rec.id = impl_->ids.next(created);
  rec.created_at = rec.updated_at = format_utc(created);
  rec.status = in.status;
  rec.spec_json = std::move(in.spec_json);
  rec.total = in.total;
  impl_->transact([&](pqxx::work& tx) {
    Params()
        .add(rec.id)
        .add(rec.created_at)
        .add(rec.updated_at)
        .add(to_string(rec.status))
        .add(rec.spec_json)
        .add(rec.total)
        .add(impl_->owner_key)
        .exec(tx,
              "INSERT INTO sweeps (id, created_at, updated_at, status, spec, total, done, failed, owner_key) "
              "VALUES ($1, $2, $3, $4, $5, $6, 0, 0, $7)");
  });
  return rec;
}

std::future<void> PostgresStore::update_sweep(const std::string& id, SweepUpdate u) {
  if (u.done && *u.done < 0) throw ValidationError("done", std::to_string(*u.done), ">= 0");
  if (u.failed && *u.failed < 0) throw ValidationError("failed", std::to_string(*u.failed), ">= 0");
  if (u.message) check_no_nul("message", *u.message);
  const std::string at = format_utc(std::chrono::system_clock::now());
  const std::optional<std::string> status = u.status ? std::optional<std::string>(to_string(*u.status)) : std::nullopt;
  try {
    impl_->transact([&](pqxx::work& tx) {
      const auto r = Params()
                         .add(status)
                         .add(u.done)
                         .add(u.done_add)
                         .add(u.failed)
                         .add(u.failed_add)
                         .add(u.message)
                         .add(at)
                         .add(id)
                         .exec(tx,
                               "UPDATE sweeps SET status = coalesce($1, status), done = coalesce($2, done) + $3, "
                               "failed = coalesce($4, failed) + $5, message = coalesce($6, message), updated_at = $7 "
                               "WHERE id = $8 RETURNING id");
      if (r.empty()) throw NotFoundError("sweep", id);
    });
  } catch (const DatabaseError&) {
    if (u.status && *u.status != SweepState::queued && *u.status != SweepState::running) {
      {
        std::lock_guard lock(impl_->unrecorded_mutex);
        impl_->unrecorded_sweeps[id] = UnrecordedSweep{*status, at, u.message};
      }
      impl_->retry_wake.notify_all();
    }
    std::promise<void> p;
    p.set_exception(std::current_exception());
    return p.get_future();
  } catch (...) {
    std::promise<void> p;
    p.set_exception(std::current_exception());
    return p.get_future();
  }
  return ready_void();
}

std::future<void> PostgresStore::put_sweep_report(const std::string& id, std::string report_json) {
  parse_document("report", report_json);
  check_no_nul("report", report_json);
  return as_future<void>([&] {
    impl_->transact([&](pqxx::work& tx) {
      if (Params().add(id).exec(tx, "SELECT 1 FROM sweeps WHERE id = $1").empty()) throw NotFoundError("sweep", id);
      Params()
          .add(id)
          .add(report_json)
          .exec(tx,
                "INSERT INTO sweep_reports (sweep_id, report) VALUES ($1, $2) "
                "ON CONFLICT (sweep_id) DO UPDATE SET report = EXCLUDED.report");
    });
  });
}

}  // namespace eelab::db
