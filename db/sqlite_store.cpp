// The SQLite store (db/sqlite_store.hpp), its opening and its writes: opening and locking the
// file, and for each write its validation in the caller's thread and the write itself as a task
// for the writer (db/internal/sqlite_writer), among them finish_run's, which records a run
// failed in place of a result that cannot be stored. The store's state is
// db/internal/sqlite_store_impl.hpp; the reads are db/sqlite_store_reads.cpp.
// (About 460 lines, at issue 12's ~450: each write is its validation and its writer task side by
// side; the sweeps' writes are the next to go to a file of their own if it grows.)
#include "db/sqlite_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <unordered_set>

#include "db/internal/codec.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/schema.hpp"
#include "db/internal/sqlite.hpp"
#include "db/internal/sqlite_readers.hpp"
#include "db/internal/sqlite_rows.hpp"
#include "db/internal/sqlite_store_impl.hpp"
#include "db/internal/store_lock.hpp"
#include "db/internal/sqlite_writer.hpp"
#include "db/internal/validation.hpp"
#include "db/summary.hpp"
#include "db/summary_columns.hpp"

namespace eelab::db {

namespace {

using detail::check_samples;
using detail::check_text;
using detail::checked_tags;
using detail::is_database_error;
using detail::parse_document;
using detail::rolled_back;
using detail::Task;
using detail::TaskImpl;
using detail::Unrecorded;
using detail::UnrecordedSweep;
using detail::Writer;
using nlohmann::json;

}  // namespace

// -----------------------------------------------------------------------------------------------
// finish_run's write. The full record goes in a savepoint of its own; when it fails with a
// DatabaseError (disk or size limit full, a value too big...) the run is recorded failed in its
// place, and when the batch fails as a whole the failure is kept by the store and retried.
namespace {

struct FinishData {
  std::string id, status, finished_at, message;
  RunSummary summary;
  std::optional<std::string> result;
  std::optional<std::pair<std::string, std::vector<unsigned char>>> samples;  // columns JSON, data
  std::int64_t rows = 0;
};

}  // namespace

class SqliteStore::Impl::FinishTask final : public Task {
 public:
  FinishTask(Impl& impl, FinishData d) : impl_(impl), d_(std::move(d)) {}
  std::future<void> future() { return promise_.get_future(); }

  bool execute(Writer& w) override {
    error_ = nullptr;
    failure_written_ = false;
    try {
      sql::Savepoint full(w.conn);
      write_full(w);
      full.release();
      impl_.drop_progress(d_.id);
      return true;
    } catch (const DatabaseError&) {
      error_ = std::current_exception();  // rolled back; the failure in its place
    } catch (...) {
      error_ = std::current_exception();  // ConflictError, NotFoundError: nothing to record
      return false;
    }
    if (rolled_back(w.conn)) return false;  // nothing to write into: the batch fails, deliver() keeps it
    try {
      w.write_failure(d_.id, d_.finished_at, unstored_result_message(d_.status, error_));
      failure_written_ = true;
      impl_.drop_progress(d_.id);
      return true;
    } catch (...) {
      return false;  // kept in memory by deliver()
    }
  }

  void deliver(std::exception_ptr batch_error) override {
    // A conflict (already finished, purged) stays a conflict even when its batch failed too.
    const bool store_error =
        (batch_error && (!error_ || is_database_error(error_))) || (!failure_written_ && is_database_error(error_));
    if (store_error || (error_ && failure_written_)) ++impl_.lost_results;
    if (store_error) {
      const std::exception_ptr cause = batch_error && !error_ ? batch_error : error_ ? error_ : batch_error;
      impl_.keep_unrecorded(d_.id, Unrecorded{d_.finished_at, unstored_result_message(d_.status, cause)});
      impl_.drop_progress(d_.id);
      promise_.set_exception(cause);
    } else if (error_ && !failure_written_) {
      promise_.set_exception(error_);
    } else {
      impl_.publish(StoreEvent::Kind::run, d_.id, failure_written_ ? "failed" : d_.status);
      if (error_) promise_.set_exception(error_);
      else promise_.set_value();
    }
  }

 private:
  void write_full(Writer& w) {
    const auto& m = d_.summary;
    w.finish.bind(1, d_.status).bind(2, d_.finished_at).bind(3, d_.message);
    int k = 4;
    for_each_summary_column(m, [&](const SummaryColumn& c, const auto& value) {
      if (c.from_result) w.finish.bind(k++, value);
    });
    w.finish.bind(k, d_.id).run();
    if (w.conn.changes() == 0) w.refuse(d_.id, "queued or running");
    w.finish_doc.bind(1, d_.result).bind(2, d_.id).run();
    if (d_.samples) {
      w.put_samples.bind(1, d_.id).bind(2, d_.samples->first).bind(3, d_.rows);
      w.put_samples.bind_blob(4, d_.samples->second.data(), d_.samples->second.size());
      w.put_samples.run();
    }
  }

  Impl& impl_;
  FinishData d_;
  std::promise<void> promise_;
  std::exception_ptr error_;
  bool failure_written_ = false;
};

// -----------------------------------------------------------------------------------------------
SqliteStore::SqliteStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SqliteStore::SqliteStore(SqliteStore&&) noexcept = default;
SqliteStore& SqliteStore::operator=(SqliteStore&&) noexcept = default;
SqliteStore::~SqliteStore() = default;

int SqliteStore::latest_schema_version() { return detail::latest_schema_version(); }

SqliteStore SqliteStore::open(const std::string& path, StoreOptions options) {
  using R = OpenError::Reason;
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (!exists && !options.create) throw OpenError(R::not_found, path, "no such file (and create is off)");
  if (exists && std::filesystem::is_directory(path, ec)) throw OpenError(R::io, path, "is a directory");

  options.queue_capacity = std::max<std::size_t>(1, options.queue_capacity);
  options.max_batch = std::max<std::size_t>(1, options.max_batch);
  options.max_readers = std::max<std::size_t>(1, options.max_readers);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  impl->readers.configure(path, options.busy_timeout, options.max_readers);
  if (options.exclusive) impl->lock_fd = detail::lock_store(path);  // before the database file is opened
  try {
    impl->write_conn = sql::Connection(path, SQLITE_OPEN_READWRITE | (options.create ? SQLITE_OPEN_CREATE : 0));
  } catch (const DatabaseError& e) {
    throw OpenError(R::io, path, e.what());
  }
  auto& conn = impl->write_conn;
  sqlite3_busy_timeout(conn.get(), static_cast<int>(options.busy_timeout.count()));

  // Nothing is written before the file has passed these checks.
  impl->schema_version = detail::inspect_database(conn, path, options.verify_on_open);

  try {
    const auto mode = sql::query_value(conn, "PRAGMA journal_mode = WAL");
    if (mode.index() != 3 || std::get<std::string>(mode) != "wal")
      throw OpenError(R::io, path, "cannot switch to WAL mode (is the file system local?)");
    conn.exec(options.durability == Durability::full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
    conn.exec("PRAGMA foreign_keys = ON; PRAGMA cache_size = -16000;");
    if (options.max_page_count > 0)
      conn.exec(("PRAGMA max_page_count = " + std::to_string(options.max_page_count)).c_str());
    if (options.max_value_bytes > 0) sqlite3_limit(conn.get(), SQLITE_LIMIT_LENGTH, options.max_value_bytes);
    detail::migrate(conn, detail::latest_schema_version());
    impl->schema_version = detail::latest_schema_version();
    conn.exec("PRAGMA optimize");
    impl->writes.open(conn, {options.queue_capacity, options.max_batch, options.retry_interval});
  } catch (const DatabaseError& e) {
    throw OpenError(R::io, path, e.what());
  }
  impl->writes.start();
  return SqliteStore(std::move(impl));
}

// --- runs --------------------------------------------------------------------------------------
std::future<RunRecord> SqliteStore::submit_run(NewRun in) {
  if (in.for_workers)
    throw ValidationError("for_workers", "true", "a shared PostgreSQL store (a SQLite file has no workers)");
  check_text("request_hash", in.request_hash, 128, true);
  check_text("version", in.version, 128, true);
  check_text("note", in.note, 10'000, true);
  if (in.idempotency_key) check_text("idempotency_key", *in.idempotency_key, 200, false);
  if (in.sweep_id) check_text("sweep_id", *in.sweep_id, 64, false);
  parse_document("request", in.request_json);
  const json normalized = parse_document("normalized_request", in.normalized_request_json);

  RunRecord rec;
  rec.robot = robot_of_request(normalized);
  summarize_request(normalized, rec.summary);
  const Timestamp created = in.created_at.value_or(std::chrono::system_clock::now());
  rec.id = impl_->ids.next(created);
  rec.status = RunState::queued;
  rec.created_at = format_utc(created);
  rec.version = std::move(in.version);
  rec.request_hash = std::move(in.request_hash);
  rec.idempotency_key = std::move(in.idempotency_key);
  rec.sweep_id = std::move(in.sweep_id);
  rec.tags = checked_tags(in.tags);
  rec.note = std::move(in.note);
  rec.request_json = std::move(in.request_json);
  rec.normalized_request_json = std::move(in.normalized_request_json);
  const std::string tags_json = json(rec.tags).dump();

  return impl_->enqueue<RunRecord>([rec = std::move(rec), tags_json](Writer& w) mutable {
    if (rec.idempotency_key) {
      std::optional<std::string> existing;
      {
        sql::Reset r(w.by_key);
        w.by_key.bind(1, *rec.idempotency_key);
        if (w.by_key.step()) existing = w.by_key.text(0);
      }
      if (existing) throw IdempotencyConflict(w.load(*existing));
    }
    if (rec.sweep_id) {
      sql::Reset r(w.sweep_exists);
      w.sweep_exists.bind(1, *rec.sweep_id);
      if (!w.sweep_exists.step()) throw NotFoundError("sweep", *rec.sweep_id);
    }
    const auto& m = rec.summary;
    w.insert_run.bind(1, rec.id)
        .bind(2, rec.robot)
        .bind(3, rec.created_at)
        .bind(4, rec.version)
        .bind(5, rec.request_hash)
        .bind(6, rec.idempotency_key)
        .bind(7, rec.sweep_id)
        .bind(8, tags_json)
        .bind(9, rec.note);
    int k = 10;
    for_each_summary_column(m, [&](const SummaryColumn& c, const auto& value) {
      if (!c.from_result) w.insert_run.bind(k++, value);
    });
    w.insert_run.run();
    w.insert_doc.bind(1, rec.id).bind(2, rec.request_json).bind(3, rec.normalized_request_json).run();
    w.write_tags(rec.id, rec.tags);
    return std::move(rec);
  });
}

std::future<void> SqliteStore::mark_running(const std::string& id, Timestamp started_at) {
  Impl* impl = impl_.get();
  return impl_->enqueue<void>(
      [id, at = format_utc(started_at)](Writer& w) {
        w.mark_running.bind(1, at).bind(2, id).run();
        if (w.conn.changes() == 0) w.refuse(id, "queued");
      },
      [impl, id] { impl->publish(StoreEvent::Kind::run, id, "running"); });
}

std::future<void> SqliteStore::finish_run(const std::string& id, FinishRun f) {
  if (!is_terminal(f.status))
    throw ValidationError("status", to_string(f.status),
                          "a terminal status (completed, time_limit, diverged, cancelled, failed)");
  check_text("message", f.message, 10'000, true);
  RunSummary summary;
  std::optional<std::string> result;
  if (!f.result_json.empty()) {
    const json doc = parse_document("result", f.result_json);
    summarize_result(doc, summary);
    if (f.message.empty())
      if (auto it = doc.find("message"); doc.is_object() && it != doc.end() && it->is_string())
        f.message = it->get<std::string>();
    result = std::move(f.result_json);
  }
  std::optional<std::pair<std::string, std::vector<unsigned char>>> samples;  // columns JSON, data
  std::int64_t rows = 0;
  if (f.samples) {
    check_samples(*f.samples);
    rows = static_cast<std::int64_t>(f.samples->rows());
    samples.emplace(json(f.samples->columns).dump(), detail::pack_doubles(f.samples->values));
  }
  FinishData d;
  d.id = id;
  d.status = to_string(f.status);
  d.finished_at = format_utc(f.finished_at.value_or(std::chrono::system_clock::now()));
  d.message = std::move(f.message);
  d.summary = summary;
  d.result = std::move(result);
  d.samples = std::move(samples);
  d.rows = rows;
  auto task = std::make_unique<Impl::FinishTask>(*impl_, std::move(d));
  auto fut = task->future();
  impl_->push(std::move(task));
  return fut;
}

void SqliteStore::update_progress(const std::string& id, const RunProgress& progress) {
  std::lock_guard lock(impl_->progress_mutex);
  impl_->progress[id] = progress;
}

RunRecord SqliteStore::patch_run(const std::string& id, const RunPatch& patch) {
  std::optional<std::vector<std::string>> tags;
  if (patch.tags) tags = checked_tags(*patch.tags);
  if (patch.note) check_text("note", *patch.note, 10'000, true);
  return impl_
      ->enqueue<RunRecord>([id, tags, note = patch.note](Writer& w) {
        if (tags) {
          w.set_tags.bind(1, json(*tags).dump()).bind(2, id).run();
          if (w.conn.changes() == 0) throw NotFoundError("run", id);
          w.delete_tags.bind(1, id).run();
          w.write_tags(id, *tags);
        }
        if (note) {
          w.set_note.bind(1, *note).bind(2, id).run();
          if (w.conn.changes() == 0) throw NotFoundError("run", id);
        }
        return w.load(id);
      })
      .get();
}

bool SqliteStore::delete_run(const std::string& id) {
  Impl* impl = impl_.get();
  return impl_
      ->enqueue<bool>([impl, id](Writer& w) {
        w.delete_run.bind(1, id).run();
        const bool deleted = w.conn.changes() > 0;
        impl->drop_progress(id);
        return deleted;
      })
      .get();
}

CancelledCounts SqliteStore::mark_unfinished_as_cancelled(Timestamp now) {
  return impl_
      ->enqueue<CancelledCounts>([at = format_utc(now)](Writer& w) {
        CancelledCounts n;
        w.cancel_runs.bind(1, at).bind(2, "cancelled: the server stopped before the run finished").run();
        n.runs = w.conn.changes();
        w.cancel_sweeps.bind(1, at)
            .bind(2, "cancelled: the server stopped before the sweep finished; POST .../resume runs the rest")
            .run();
        n.sweeps = w.conn.changes();
        return n;
      })
      .get();
}

// --- sweeps ------------------------------------------------------------------------------------
SweepRecord SqliteStore::create_sweep(NewSweep in) {
  parse_document("spec", in.spec_json);
  if (in.total < 0) throw ValidationError("total", std::to_string(in.total), ">= 0");
  SweepRecord rec;
  const Timestamp created = in.created_at.value_or(std::chrono::system_clock::now());
  rec.id = impl_->ids.next(created);
  rec.created_at = rec.updated_at = format_utc(created);
  rec.status = in.status;
  rec.spec_json = std::move(in.spec_json);
  rec.total = in.total;
  return impl_
      ->enqueue<SweepRecord>([rec = std::move(rec)](Writer& w) mutable {
        w.insert_sweep.bind(1, rec.id)
            .bind(2, rec.created_at)
            .bind(3, rec.updated_at)
            .bind(4, to_string(rec.status))
            .bind(5, rec.spec_json)
            .bind(6, rec.total)
            .run();
        return std::move(rec);
      })
      .get();
}

std::future<void> SqliteStore::update_sweep(const std::string& id, SweepUpdate u) {
  if (u.done && *u.done < 0) throw ValidationError("done", std::to_string(*u.done), ">= 0");
  if (u.failed && *u.failed < 0) throw ValidationError("failed", std::to_string(*u.failed), ">= 0");
  const std::string at = format_utc(std::chrono::system_clock::now());
  auto fn = [id, u, at](Writer& w) {
    w.update_sweep.bind(1, u.status ? std::optional<std::string>(to_string(*u.status)) : std::nullopt)
        .bind(2, u.done)
        .bind(3, u.done_add)
        .bind(4, u.failed)
        .bind(5, u.failed_add)
        .bind(6, u.message)
        .bind(7, at)
        .bind(8, id)
        .run();
    if (w.conn.changes() == 0) throw NotFoundError("sweep", id);
  };
  auto task = std::make_unique<TaskImpl<void, decltype(fn)>>(std::move(fn));
  {
    Impl* impl = impl_.get();
    task->on_committed = [impl, id, status = std::string(u.status ? to_string(*u.status) : "running")] {
      impl->publish(StoreEvent::Kind::sweep, id, status);
    };
  }
  if (u.status && *u.status != SweepState::queued && *u.status != SweepState::running) {
    // A sweep's final status is not lost with its write: kept, shown by reads, retried.
    Impl* impl = impl_.get();
    task->on_store_error = [impl, id, at, status = std::string(to_string(*u.status)),
                            message = u.message](std::exception_ptr) {
      impl->keep_unrecorded_sweep(id, UnrecordedSweep{status, at, message});
    };
  }
  auto fut = task->future();
  impl_->push(std::move(task));
  return fut;
}

std::future<void> SqliteStore::put_sweep_report(const std::string& id, std::string report_json) {
  parse_document("report", report_json);
  return impl_->enqueue<void>([id, report = std::move(report_json)](Writer& w) {
    {
      sql::Reset r(w.sweep_exists);
      w.sweep_exists.bind(1, id);
      if (!w.sweep_exists.step()) throw NotFoundError("sweep", id);
    }
    w.put_report.bind(1, id).bind(2, report).run();
  });
}

void SqliteStore::flush() {
  impl_->enqueue<void>([](Writer&) {}).get();
}

void SqliteStore::optimize() {
  impl_->enqueue<void>([](Writer& w) { w.conn.exec("ANALYZE"); }).get();
}

WriterStats SqliteStore::writer_stats() const {
  WriterStats s = impl_->writes.stats();
  s.lost_results = impl_->lost_results;
  return s;
}

std::shared_ptr<void> SqliteStore::subscribe(StoreListener listener) {
  return impl_->events.subscribe(std::move(listener));
}

int SqliteStore::schema_version() const { return impl_->schema_version; }
const std::string& SqliteStore::path() const { return impl_->path; }

}  // namespace eelab::db
