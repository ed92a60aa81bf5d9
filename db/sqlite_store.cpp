#include "db/sqlite_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include "db/internal/codec.hpp"
#include "db/internal/query_plan.hpp"
#include "db/internal/schema.hpp"
#include "db/internal/sqlite.hpp"
#include "db/internal/validation.hpp"
#include "db/summary.hpp"

namespace eelab::db {

namespace {

using nlohmann::json;
using detail::check_samples;
using detail::check_text;
using detail::checked_tags;
using detail::parse_document;
using detail::parse_tags;

// ---------------------------------------------------------------------------------------------
// Columns of a run as every read selects them; read_run() depends on this order.
constexpr const char* kRunColumns =
    "r.id, r.robot, r.status, r.created_at, r.started_at, r.finished_at, r.version, r.request_hash, "
    "r.idempotency_key, r.sweep_id, r.tags, r.note, r.message, "
    "r.links, r.pattern, r.alpha_deg, r.omega_deg_s, r.delta_deg, r.gamma_deg, r.tau_x_n, r.solver_method, r.rtol, "
    "r.distance_m, r.time_s, r.energy_j, r.cot, r.mean_power_w, r.mean_speed_m_s, r.energy_balance_residual, "
    "(SELECT s.row_count FROM samples s WHERE s.run_id = r.id)";
constexpr int kDocColumn = 30;  // first column after kRunColumns
constexpr const char* kDocColumns = ", d.request, d.normalized_request, d.result";
constexpr const char* kDocJoin = " LEFT JOIN run_documents d ON d.run_id = r.id";

RunRecord read_run(const sql::Statement& s, bool docs) {
  RunRecord r;
  r.id = s.text(0);
  r.robot = s.text(1);
  r.status = parse_run_state(s.text(2)).value_or(RunState::failed);
  r.created_at = s.text(3);
  r.started_at = s.opt_text(4);
  r.finished_at = s.opt_text(5);
  r.version = s.text(6);
  r.request_hash = s.text(7);
  r.idempotency_key = s.opt_text(8);
  r.sweep_id = s.opt_text(9);
  r.tags = parse_tags(s.text(10));
  r.note = s.text(11);
  r.message = s.text(12);
  auto& m = r.summary;
  m.links = s.opt_int64(13);
  m.pattern = s.opt_text(14);
  m.alpha_deg = s.opt_real(15);
  m.omega_deg_s = s.opt_real(16);
  m.delta_deg = s.opt_real(17);
  m.gamma_deg = s.opt_real(18);
  m.tau_x_n = s.opt_real(19);
  m.solver_method = s.opt_text(20);
  m.rtol = s.opt_real(21);
  m.distance_m = s.opt_real(22);
  m.time_s = s.opt_real(23);
  m.energy_j = s.opt_real(24);
  m.cot = s.opt_real(25);
  m.mean_power_w = s.opt_real(26);
  m.mean_speed_m_s = s.opt_real(27);
  m.energy_balance_residual = s.opt_real(28);
  r.sample_rows = s.opt_int64(29).value_or(0);
  if (docs) {
    r.request_json = s.text(kDocColumn);
    r.normalized_request_json = s.text(kDocColumn + 1);
    r.result_json = s.opt_text(kDocColumn + 2);
  }
  return r;
}

SweepRecord read_sweep(const sql::Statement& s) {
  SweepRecord r;
  r.id = s.text(0);
  r.created_at = s.text(1);
  r.updated_at = s.text(2);
  r.status = parse_sweep_state(s.text(3)).value_or(SweepState::failed);
  r.spec_json = s.text(4);
  r.total = s.int64(5);
  r.done = s.int64(6);
  r.failed = s.int64(7);
  r.message = s.text(8);
  return r;
}
constexpr const char* kSweepColumns = "id, created_at, updated_at, status, spec, total, done, failed, message";

// The index of a sortable field: (field, id), created by schema version 2; the primary key's for id.
std::string index_of(const detail::FieldInfo& f) {
  return f.name == "id" ? std::string("sqlite_autoindex_runs_1") : "runs_by_" + std::string(f.name);
}

std::string get_run_sql() {
  return std::string("SELECT ") + kRunColumns + kDocColumns + " FROM runs r" + kDocJoin + " WHERE r.id = ?";
}

// ---------------------------------------------------------------------------------------------
// Validation of writes (in the caller's thread, before anything is queued).

// ---------------------------------------------------------------------------------------------
// Writes queued to the writer thread. A task runs inside its batch's transaction, in its own
// savepoint; its promise is kept until the batch has committed.

struct Writer;

// True when the connection has no open transaction (SQLite rolled it back after an error).
bool rolled_back(sql::Connection& c) { return sqlite3_get_autocommit(c.get()) != 0; }

bool is_database_error(std::exception_ptr e) {
  if (!e) return false;
  try {
    std::rethrow_exception(e);
  } catch (const DatabaseError&) {
    return true;
  } catch (...) {
    return false;
  }
}

class Task {
 public:
  virtual ~Task() = default;
  virtual bool execute(Writer& w) = 0;             // false: it failed (error kept), roll it back
  virtual void deliver(std::exception_ptr batch_error) = 0;  // after COMMIT (or its failure)
};

template <class R, class F>
class TaskImpl final : public Task {
 public:
  explicit TaskImpl(F fn) : fn_(std::move(fn)) {}
  std::future<R> future() { return promise_.get_future(); }

  bool execute(Writer& w) override {
    try {
      if constexpr (std::is_void_v<R>) fn_(w);
      else value_.emplace(fn_(w));
      return true;
    } catch (...) {
      error_ = std::current_exception();
      value_.reset();
      return false;
    }
  }
  // Called (on the writer) instead of losing the write when the store failed it: a
  // DatabaseError of its own, or its batch's BEGIN/COMMIT failing.
  std::function<void(std::exception_ptr)> on_store_error;

  void deliver(std::exception_ptr batch_error) override {
    if (on_store_error && (batch_error || is_database_error(error_))) on_store_error(batch_error ? batch_error : error_);
    if (error_) promise_.set_exception(error_);
    else if (batch_error) promise_.set_exception(batch_error);
    else if constexpr (std::is_void_v<R>) promise_.set_value();
    else promise_.set_value(std::move(*value_));
  }

 private:
  struct Empty {};
  F fn_;
  std::promise<R> promise_;
  std::optional<std::conditional_t<std::is_void_v<R>, Empty, R>> value_;
  std::exception_ptr error_;
};

// The write connection's prepared statements: only the writer thread touches them.
struct Writer {
  sql::Connection& conn;
  sql::Statement get_run, status_of, by_key, sweep_exists, insert_run, insert_doc, insert_tag, delete_tags,
      set_tags, set_note, mark_running, finish, finish_doc, put_samples, delete_run, cancel_runs, cancel_sweeps,
      insert_sweep, update_sweep, get_sweep, put_report, final_sweep;

  explicit Writer(sql::Connection& c)
      : conn(c),
        get_run(c, get_run_sql()),
        status_of(c, "SELECT status FROM runs WHERE id = ?"),
        by_key(c, "SELECT id FROM runs WHERE idempotency_key = ?"),
        sweep_exists(c, "SELECT 1 FROM sweeps WHERE id = ?"),
        insert_run(c,
                   "INSERT INTO runs (id, robot, status, created_at, version, request_hash, idempotency_key, "
                   "sweep_id, tags, note, links, pattern, alpha_deg, omega_deg_s, delta_deg, gamma_deg, tau_x_n, "
                   "solver_method, rtol, seq) VALUES (?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                   "(SELECT coalesce(max(seq), 0) + 1 FROM runs))"),
        insert_doc(c, "INSERT INTO run_documents (run_id, request, normalized_request) VALUES (?, ?, ?)"),
        insert_tag(c, "INSERT INTO run_tags (run_id, tag) VALUES (?, ?)"),
        delete_tags(c, "DELETE FROM run_tags WHERE run_id = ?"),
        set_tags(c, "UPDATE runs SET tags = ? WHERE id = ?"),
        set_note(c, "UPDATE runs SET note = ? WHERE id = ?"),
        mark_running(c, "UPDATE runs SET status = 'running', started_at = ? WHERE id = ? AND status = 'queued'"),
        finish(c,
               "UPDATE runs SET status = ?, finished_at = ?, message = ?, distance_m = ?, time_s = ?, energy_j = ?, "
               "cot = ?, mean_power_w = ?, mean_speed_m_s = ?, energy_balance_residual = ? "
               "WHERE id = ? AND status IN ('queued', 'running')"),
        finish_doc(c, "UPDATE run_documents SET result = ? WHERE run_id = ?"),
        put_samples(c, "INSERT OR REPLACE INTO samples (run_id, columns, row_count, data) VALUES (?, ?, ?, ?)"),
        delete_run(c, "DELETE FROM runs WHERE id = ?"),
        cancel_runs(c,
                    "UPDATE runs SET status = 'cancelled', finished_at = ?, "
                    "message = CASE WHEN message = '' THEN ? ELSE message END "
                    "WHERE status IN ('queued', 'running')"),
        cancel_sweeps(c,
                      "UPDATE sweeps SET status = 'cancelled', updated_at = ?, message = ? "
                      "WHERE status IN ('queued', 'running')"),
        insert_sweep(c,
                     "INSERT INTO sweeps (id, created_at, updated_at, status, spec, total, done, failed) "
                     "VALUES (?, ?, ?, ?, ?, ?, 0, 0)"),
        update_sweep(c,
                     "UPDATE sweeps SET status = coalesce(?, status), done = coalesce(?, done) + ?, "
                     "failed = coalesce(?, failed) + ?, message = coalesce(?, message), updated_at = ? WHERE id = ?"),
        get_sweep(c, std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE id = ?"),
        put_report(c, "INSERT OR REPLACE INTO sweep_reports (sweep_id, report) VALUES (?, ?)"),
        final_sweep(c,
                    "UPDATE sweeps SET status = ?, message = coalesce(?, message), updated_at = ? "
                    "WHERE id = ? AND status IN ('queued', 'running')") {}

  RunRecord load(const std::string& id) {
    sql::Reset r(get_run);
    get_run.bind(1, id);
    if (!get_run.step()) throw NotFoundError("run", id);
    return read_run(get_run, true);
  }

  // For a write that matched no row: NotFoundError, or ConflictError naming the status.
  [[noreturn]] void refuse(const std::string& id, const char* wanted) {
    sql::Reset r(status_of);
    status_of.bind(1, id);
    if (!status_of.step()) throw NotFoundError("run", id);
    throw ConflictError("run " + id + " is " + status_of.text(0) + ", not " + wanted);
  }

  void write_tags(const std::string& id, const std::vector<std::string>& tags) {
    for (const auto& t : tags) insert_tag.bind(1, id).bind(2, t).run();
  }

  // A run recorded `failed` without result, summary or samples (its result could not be stored).
  // No change when the run has finished meanwhile or is gone.
  void write_failure(const std::string& id, const std::string& finished_at, const std::string& message) {
    const std::optional<double> none;
    finish.bind(1, std::string("failed")).bind(2, finished_at).bind(3, message);
    for (int i = 4; i <= 10; ++i) finish.bind(i, none);
    finish.bind(11, id).run();
  }
};

// A finished run whose failure record is not written yet: shown by reads, retried by the writer.
struct Unrecorded {
  std::string finished_at, message;
};
// A sweep's final status that could not be written (kept and retried the same way).
struct UnrecordedSweep {
  std::string status, updated_at;
  std::optional<std::string> message;
};

// Reader connections, each with its own statements, handed out one per thread at a time.
struct Reader {
  sql::Connection conn;
  sql::Statement get_run, get_samples, get_sweep, list_sweeps, get_report;
  std::unordered_map<std::string, sql::Statement> cache;  // list queries by SQL text

  Reader(const std::string& path, std::chrono::milliseconds busy)
      : conn(path, SQLITE_OPEN_READWRITE) {
    sqlite3_busy_timeout(conn.get(), static_cast<int>(busy.count()));
    // Readers map the file (shared by all of them through the OS page cache).
    conn.exec("PRAGMA query_only = ON; PRAGMA cache_size = -16000; PRAGMA mmap_size = 1073741824;");
    get_run = sql::Statement(conn, get_run_sql());
    get_samples = sql::Statement(conn, "SELECT columns, row_count, data FROM samples WHERE run_id = ?");
    get_sweep = sql::Statement(conn, std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE id = ?");
    list_sweeps = sql::Statement(
        conn, std::string("SELECT ") + kSweepColumns + " FROM sweeps ORDER BY created_at DESC, id DESC LIMIT ?");
    get_report = sql::Statement(conn, "SELECT report FROM sweep_reports WHERE sweep_id = ?");
  }

  sql::Statement& cached(const std::string& text) {
    auto it = cache.find(text);
    if (it != cache.end()) return it->second;
    if (cache.size() >= 256) cache.clear();  // the whitelist keeps the variety small
    return cache.emplace(text, sql::Statement(conn, text)).first->second;
  }
};

}  // namespace

// -----------------------------------------------------------------------------------------------
struct SqliteStore::Impl {
  std::string path;
  StoreOptions options;
  int schema_version = 0;
  detail::IdGenerator ids;

  sql::Connection write_conn;
  std::unique_ptr<Writer> writer;
  std::thread thread;

  std::mutex queue_mutex;
  std::condition_variable work_ready, space_ready;
  std::deque<std::unique_ptr<Task>> queue;
  bool stopping = false;
  WriterStats stats;  // guarded by queue_mutex
  std::size_t writes_since_optimize = 0;  // writer thread only

  mutable std::mutex pool_mutex;
  mutable std::condition_variable pool_ready;
  mutable std::vector<std::unique_ptr<Reader>> idle;
  mutable std::size_t readers_open = 0;

  mutable std::mutex progress_mutex;
  std::unordered_map<std::string, RunProgress> progress;

  mutable std::mutex unrecorded_mutex;
  std::map<std::string, Unrecorded> unrecorded;      // guarded by unrecorded_mutex
  std::map<std::string, UnrecordedSweep> unrecorded_sweeps;  // guarded by unrecorded_mutex
  std::atomic<std::size_t> unrecorded_count{0};
  std::atomic<std::uint64_t> lost_results{0};
  std::chrono::steady_clock::time_point next_retry;  // writer thread only

  class FinishTask;  // finish_run's write (below)

  int lock_fd = -1;  // flock()ed "<path>.lock" (StoreOptions::exclusive)

  ~Impl() {
    stop();
    if (lock_fd >= 0) ::close(lock_fd);  // after every connection has closed
  }

  // --- writer ------------------------------------------------------------------------------
  template <class R, class F>
  std::future<R> enqueue(F fn) {
    auto task = std::make_unique<TaskImpl<R, F>>(std::move(fn));
    auto fut = task->future();
    push(std::move(task));
    return fut;
  }

  void push(std::unique_ptr<Task> task) {
    {
      std::unique_lock lock(queue_mutex);
      space_ready.wait(lock, [&] { return stopping || queue.size() < options.queue_capacity; });
      if (stopping) throw StoreError("the run store is closed");
      queue.push_back(std::move(task));
    }
    work_ready.notify_one();
  }

  // --- finished runs whose failure is not written yet --------------------------------------
  void keep_unrecorded(const std::string& id, Unrecorded u) {
    next_retry = std::chrono::steady_clock::now() + options.retry_interval;  // called on the writer
    {
      std::lock_guard lock(unrecorded_mutex);
      unrecorded[id] = std::move(u);
      unrecorded_count = unrecorded.size() + unrecorded_sweeps.size();
    }
    work_ready.notify_one();  // the writer starts its retries
  }
  void keep_unrecorded_sweep(const std::string& id, UnrecordedSweep u) {
    next_retry = std::chrono::steady_clock::now() + options.retry_interval;  // called on the writer
    {
      std::lock_guard lock(unrecorded_mutex);
      unrecorded_sweeps[id] = std::move(u);
      unrecorded_count = unrecorded.size() + unrecorded_sweeps.size();
    }
    work_ready.notify_one();
  }
  void attach_unrecorded(SweepRecord& r) const {
    if (unrecorded_count == 0 || (r.status != SweepState::queued && r.status != SweepState::running)) return;
    std::lock_guard lock(unrecorded_mutex);
    if (auto it = unrecorded_sweeps.find(r.id); it != unrecorded_sweeps.end()) {
      r.status = parse_sweep_state(it->second.status).value_or(SweepState::failed);
      if (it->second.message) r.message = *it->second.message;
      r.updated_at = it->second.updated_at;
    }
  }

  // On the writer: writes the kept failures in one transaction; they stay kept if it fails.
  void retry_unrecorded() noexcept {
    std::map<std::string, Unrecorded> todo;
    std::map<std::string, UnrecordedSweep> todo_sweeps;
    {
      std::lock_guard lock(unrecorded_mutex);
      todo = unrecorded;
      todo_sweeps = unrecorded_sweeps;
    }
    if (todo.empty() && todo_sweeps.empty()) return;
    try {
      sql::Transaction tx(write_conn, sql::Transaction::Mode::immediate);
      for (const auto& [id, u] : todo) writer->write_failure(id, u.finished_at, u.message);
      for (const auto& [id, u] : todo_sweeps)
        writer->final_sweep.bind(1, u.status).bind(2, u.message).bind(3, u.updated_at).bind(4, id).run();
      tx.commit();
    } catch (...) {
      next_retry = std::chrono::steady_clock::now() + options.retry_interval;
      return;
    }
    std::lock_guard lock(unrecorded_mutex);
    for (const auto& [id, u] : todo) {
      auto it = unrecorded.find(id);
      if (it != unrecorded.end() && it->second.message == u.message) unrecorded.erase(it);
    }
    for (const auto& [id, u] : todo_sweeps) {
      auto it = unrecorded_sweeps.find(id);
      if (it != unrecorded_sweeps.end() && it->second.updated_at == u.updated_at) unrecorded_sweeps.erase(it);
    }
    unrecorded_count = unrecorded.size() + unrecorded_sweeps.size();
  }

  void writer_loop() {
    std::vector<std::unique_ptr<Task>> batch;
    for (;;) {
      if (unrecorded_count > 0 && std::chrono::steady_clock::now() >= next_retry) retry_unrecorded();
      {
        std::unique_lock lock(queue_mutex);
        if (unrecorded_count > 0)  // wake for the next retry even without work
          work_ready.wait_until(lock, next_retry, [&] { return stopping || !queue.empty(); });
        else
          work_ready.wait(lock, [&] { return stopping || !queue.empty() || unrecorded_count > 0; });
        if (queue.empty() && stopping) {  // everything is written; one last try for the kept failures
          lock.unlock();
          if (unrecorded_count > 0) retry_unrecorded();
          return;
        }
        if (queue.empty()) continue;
        while (!queue.empty() && batch.size() < options.max_batch) {
          batch.push_back(std::move(queue.front()));
          queue.pop_front();
        }
      }
      space_ready.notify_all();
      run_batch(batch);
      writes_since_optimize += batch.size();
      batch.clear();
      if (writes_since_optimize >= 10'000) {  // keep the planner's statistics current as the store grows
        writes_since_optimize = 0;
        try {
          write_conn.exec("PRAGMA optimize");
        } catch (...) {  // statistics only: a failure here loses nothing
        }
      }
    }
  }

  void run_batch(std::vector<std::unique_ptr<Task>>& batch) {
    std::exception_ptr batch_error;
    std::uint64_t failed = 0;
    try {
      sql::Transaction tx(write_conn, sql::Transaction::Mode::immediate);
      for (auto& task : batch) {
        // After some errors (I/O, disk full) SQLite rolls the whole transaction back itself: the
        // rest of the batch must not run in autocommit, one statement at a time. It all fails.
        if (rolled_back(write_conn)) throw DatabaseError(SQLITE_ABORT, "the transaction was rolled back after a write error");
        sql::Savepoint sp(write_conn);
        if (task->execute(*writer)) {
          sp.release();
        } else {
          ++failed;
        }
      }
      if (rolled_back(write_conn)) throw DatabaseError(SQLITE_ABORT, "the transaction was rolled back after a write error");
      tx.commit();
    } catch (...) {
      batch_error = std::current_exception();
    }
    {
      std::lock_guard lock(queue_mutex);
      stats.writes += batch.size();
      stats.failed_writes += batch_error ? batch.size() : failed;
      if (!batch_error) ++stats.batches;
    }
    for (auto& task : batch) task->deliver(batch_error);
  }

  void stop() noexcept {
    {
      std::lock_guard lock(queue_mutex);
      if (stopping && !thread.joinable()) return;
      stopping = true;
    }
    work_ready.notify_all();
    space_ready.notify_all();
    if (thread.joinable()) thread.join();
    {
      std::lock_guard lock(pool_mutex);
      idle.clear();  // every lease has been returned: the store is being destroyed
    }
    if (writer) {  // only a store that opened fully is written to here
      try {
        write_conn.exec("PRAGMA optimize");
      } catch (...) {
      }
      writer.reset();  // finalize the statements before the connection closes
    }
    write_conn.close();
  }

  // --- readers -----------------------------------------------------------------------------
  class Lease {
   public:
    Lease(const Impl& impl, std::unique_ptr<Reader> r) : impl_(impl), r_(std::move(r)) {}
    ~Lease() {
      {
        std::lock_guard lock(impl_.pool_mutex);
        if (r_) impl_.idle.push_back(std::move(r_));
      }
      impl_.pool_ready.notify_one();
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Reader* operator->() { return r_.get(); }
    Reader& operator*() { return *r_; }

   private:
    const Impl& impl_;
    std::unique_ptr<Reader> r_;
  };

  Lease reader() const {
    std::unique_lock lock(pool_mutex);
    pool_ready.wait(lock, [&] { return !idle.empty() || readers_open < options.max_readers; });
    if (!idle.empty()) {
      auto r = std::move(idle.back());
      idle.pop_back();
      return Lease(*this, std::move(r));
    }
    ++readers_open;
    lock.unlock();
    try {
      return Lease(*this, std::make_unique<Reader>(path, options.busy_timeout));
    } catch (...) {
      std::lock_guard relock(pool_mutex);
      --readers_open;
      pool_ready.notify_one();
      throw;
    }
  }

  void attach_progress(RunRecord& r) const {
    if (r.status != RunState::running && r.status != RunState::queued) return;
    if (unrecorded_count > 0) {  // a finished run whose failure the store has not taken yet
      std::lock_guard lock(unrecorded_mutex);
      if (auto it = unrecorded.find(r.id); it != unrecorded.end()) {
        r.status = RunState::failed;
        r.finished_at = it->second.finished_at;
        r.message = it->second.message;
        r.progress.reset();
        return;
      }
    }
    if (r.status != RunState::running) return;
    std::lock_guard lock(progress_mutex);
    if (auto it = progress.find(r.id); it != progress.end()) r.progress = it->second;
  }
  void drop_progress(const std::string& id) {
    std::lock_guard lock(progress_mutex);
    progress.erase(id);
  }
};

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
    const bool store_error = (batch_error && (!error_ || is_database_error(error_))) ||
                             (!failure_written_ && is_database_error(error_));
    if (store_error || (error_ && failure_written_)) ++impl_.lost_results;
    if (store_error) {
      const std::exception_ptr cause = batch_error && !error_ ? batch_error : error_ ? error_ : batch_error;
      impl_.keep_unrecorded(d_.id, Unrecorded{d_.finished_at, unstored_result_message(d_.status, cause)});
      impl_.drop_progress(d_.id);
      promise_.set_exception(cause);
    } else if (error_) {
      promise_.set_exception(error_);
    } else {
      promise_.set_value();
    }
  }

 private:
  void write_full(Writer& w) {
    const auto& m = d_.summary;
    w.finish.bind(1, d_.status)
        .bind(2, d_.finished_at)
        .bind(3, d_.message)
        .bind(4, m.distance_m)
        .bind(5, m.time_s)
        .bind(6, m.energy_j)
        .bind(7, m.cot)
        .bind(8, m.mean_power_w)
        .bind(9, m.mean_speed_m_s)
        .bind(10, m.energy_balance_residual)
        .bind(11, d_.id)
        .run();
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

namespace {

// flock()s "<path>.lock" (created if missing, never removed: removing a lock file races with the
// next process taking it) and writes our pid into it. Returns the descriptor, which holds the
// lock until it is closed or the process dies (kill -9 included). A side file, not the database:
// SQLite's own POSIX locks on the database are dropped by any close() of that file in the
// process, and the side file keeps the -wal and -shm files out of it.
int lock_store(const std::string& path) {
  using R = OpenError::Reason;
  const std::string lock_path = path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw OpenError(R::io, path, "cannot open the lock file " + lock_path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const auto n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    std::string holder(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (err == EWOULDBLOCK)
      throw OpenError(R::locked, path,
                      "another process" + (holder.empty() ? std::string() : " (pid " + holder + ")") +
                          " has it open (" + lock_path + " is locked); stop that server or use another database");
    throw OpenError(R::io, path, "cannot lock " + lock_path + ": " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // the pid is informative only
  }
  return fd;
}

}  // namespace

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
  if (options.exclusive) impl->lock_fd = lock_store(path);  // before the database file is opened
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
    impl->writer = std::make_unique<Writer>(conn);
  } catch (const DatabaseError& e) {
    throw OpenError(R::io, path, e.what());
  }
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->writer_loop(); });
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
        .bind(9, rec.note)
        .bind(10, m.links)
        .bind(11, m.pattern)
        .bind(12, m.alpha_deg)
        .bind(13, m.omega_deg_s)
        .bind(14, m.delta_deg)
        .bind(15, m.gamma_deg)
        .bind(16, m.tau_x_n)
        .bind(17, m.solver_method)
        .bind(18, m.rtol)
        .run();
    w.insert_doc.bind(1, rec.id).bind(2, rec.request_json).bind(3, rec.normalized_request_json).run();
    w.write_tags(rec.id, rec.tags);
    return std::move(rec);
  });
}


std::future<void> SqliteStore::mark_running(const std::string& id, Timestamp started_at) {
  return impl_->enqueue<void>([id, at = format_utc(started_at)](Writer& w) {
    w.mark_running.bind(1, at).bind(2, id).run();
    if (w.conn.changes() == 0) w.refuse(id, "queued");
  });
}

std::future<void> SqliteStore::finish_run(const std::string& id, FinishRun f) {
  if (!is_terminal(f.status))
    throw ValidationError("status", to_string(f.status), "a terminal status (completed, time_limit, diverged, cancelled, failed)");
  check_text("message", f.message, 10'000, true);
  RunSummary summary;
  std::optional<std::string> result;
  if (!f.result_json.empty()) {
    const json doc = parse_document("result", f.result_json);
    summarize_result(doc, summary);
    if (f.message.empty())
      if (auto it = doc.find("message"); doc.is_object() && it != doc.end() && it->is_string()) f.message = it->get<std::string>();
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

std::optional<RunRecord> SqliteStore::get_run(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_run;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  RunRecord rec = read_run(s, true);
  impl_->attach_progress(rec);
  return rec;
}

RunPage SqliteStore::list_runs(const RunQuery& query) const {
  const detail::ListPlan plan = detail::plan_list(query);
  const std::string select_columns = std::string("SELECT ") + kRunColumns + (query.include_documents ? kDocColumns : "");

  RunPage page;
  const bool resume_in_null_phase = plan.cursor && plan.cursor->null_phase;
  std::size_t value_rows = 0;
  {
    auto r = impl_->reader();
    sql::Transaction read(r->conn, sql::Transaction::Mode::deferred);  // one snapshot for count and items

    // The tag filter is read from run_tags (IN) for the count; for the page see `walk` below.
    std::vector<std::string> conditions = plan.conditions;
    std::vector<sql::Value> binds = plan.binds;
    const std::string tag_in = "r.id IN (SELECT t.run_id FROM run_tags t WHERE t.tag = ?)";
    if (plan.tag) {
      conditions.push_back(tag_in);
      binds.push_back(*plan.tag);
    }
    if (plan.tag && plan.conditions.empty()) {  // the tag alone: its rows in run_tags are the count
      auto& n = r->cached("SELECT count(*) FROM run_tags WHERE tag = ?");
      sql::Reset reset_n(n);
      n.bind(1, *plan.tag);
      page.total = n.step() ? n.int64(0) : 0;
    } else {
      auto& s = r->cached("SELECT count(*) FROM runs r" + detail::where_clause(conditions));
      sql::Reset reset(s);
      int i = 1;
      for (const auto& v : binds) s.bind(i++, v);
      if (s.step()) page.total = s.int64(0);
    }
    std::int64_t runs = 0;  // ~ the number of runs (max(seq) is one index step, count(*) a scan)
    {
      auto& m = r->cached("SELECT coalesce(max(seq), 0) FROM runs");
      sql::Reset reset_m(m);
      runs = m.step() ? m.int64(0) : 0;
    }
    // Which index answers the page. Walking the sort index and filtering costs about
    // limit * runs / matches rows; reading the matches through a filter's index and sorting them
    // costs about `matches`. The count is known, so the cheaper plan is forced when the walk wins
    // (the planner's estimates are often far off for such combinations); otherwise SQLite picks.
    // A tag filter follows: probed per row (EXISTS) on a walk, read from run_tags (IN) otherwise.
    const std::int64_t page_rows = static_cast<std::int64_t>(plan.limit + 1);
    const bool walk = !plan.conditions.empty() || plan.tag ? page.total * page.total > page_rows * runs : false;
    if (walk && plan.tag) conditions.back() = "EXISTS (SELECT 1 FROM run_tags t WHERE t.tag = ? AND t.run_id = r.id)";
    const std::string select = select_columns + " FROM runs r" + (walk ? " INDEXED BY " + index_of(*plan.sort) : "") +
                               (query.include_documents ? kDocJoin : "");

    // Keyset pages in up to two phases (detail::page_phases).
    const std::size_t want = plan.limit + 1;  // one more than a page tells whether there is a next
    page.items.reserve(want);
    for (const auto& phase : detail::page_phases(plan, conditions, false)) {
      if (!phase.with_values && page.items.size() >= want) break;
      auto& s = r->cached(select + phase.sql);
      sql::Reset reset(s);
      int i = 1;
      for (const auto& v : binds) s.bind(i++, v);
      for (const auto& v : phase.binds) s.bind(i++, v);
      s.bind(i, static_cast<std::int64_t>(want - page.items.size()));
      while (s.step()) page.items.push_back(read_run(s, query.include_documents));
      if (phase.with_values) value_rows = page.items.size();
    }
    read.commit();
  }  // the connection goes back to the pool

  if (page.items.size() > plan.limit) {
    page.items.resize(plan.limit);
    const std::size_t last = plan.limit - 1;
    const detail::Cursor c = detail::cursor_after(page.items[last], plan, resume_in_null_phase || last >= value_rows);
    page.next_cursor = detail::encode_cursor(c);
  }
  for (auto& item : page.items) impl_->attach_progress(item);
  return page;
}

std::optional<SampleTable> SqliteStore::get_samples(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_samples;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  SampleTable t;
  for (const auto& c : json::parse(s.text(0))) t.columns.push_back(c.get<std::string>());
  const auto data = s.blob(2);
  t.values = detail::unpack_doubles(data.data(), data.size());
  return t;
}

RunRecord SqliteStore::patch_run(const std::string& id, const RunPatch& patch) {
  std::optional<std::vector<std::string>> tags;
  if (patch.tags) tags = checked_tags(*patch.tags);
  if (patch.note) check_text("note", *patch.note, 10'000, true);
  return impl_->enqueue<RunRecord>([id, tags, note = patch.note](Writer& w) {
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
  }).get();
}

bool SqliteStore::delete_run(const std::string& id) {
  Impl* impl = impl_.get();
  return impl_->enqueue<bool>([impl, id](Writer& w) {
    w.delete_run.bind(1, id).run();
    const bool deleted = w.conn.changes() > 0;
    impl->drop_progress(id);
    return deleted;
  }).get();
}

CancelledCounts SqliteStore::mark_unfinished_as_cancelled(Timestamp now) {
  return impl_->enqueue<CancelledCounts>([at = format_utc(now)](Writer& w) {
    CancelledCounts n;
    w.cancel_runs.bind(1, at).bind(2, "cancelled: the server stopped before the run finished").run();
    n.runs = w.conn.changes();
    w.cancel_sweeps.bind(1, at).bind(2, "cancelled: the server stopped before the sweep finished; POST .../resume runs the rest").run();
    n.sweeps = w.conn.changes();
    return n;
  }).get();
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
  return impl_->enqueue<SweepRecord>([rec = std::move(rec)](Writer& w) mutable {
    w.insert_sweep.bind(1, rec.id)
        .bind(2, rec.created_at)
        .bind(3, rec.updated_at)
        .bind(4, to_string(rec.status))
        .bind(5, rec.spec_json)
        .bind(6, rec.total)
        .run();
    return std::move(rec);
  }).get();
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
  if (u.status && *u.status != SweepState::queued && *u.status != SweepState::running) {
    // A sweep's final status is not lost with its write: kept, shown by reads, retried.
    Impl* impl = impl_.get();
    task->on_store_error = [impl, id, at, status = std::string(to_string(*u.status)), message = u.message](std::exception_ptr) {
      impl->keep_unrecorded_sweep(id, UnrecordedSweep{status, at, message});
    };
  }
  auto fut = task->future();
  impl_->push(std::move(task));
  return fut;
}

std::optional<SweepRecord> SqliteStore::get_sweep(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_sweep;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  SweepRecord rec = read_sweep(s);
  impl_->attach_unrecorded(rec);
  return rec;
}

std::vector<SweepRecord> SqliteStore::list_sweeps(std::size_t limit) const {
  if (limit < 1 || limit > kMaxListLimit)
    throw QueryError("limit", std::to_string(limit), "1 <= limit <= " + std::to_string(kMaxListLimit));
  auto r = impl_->reader();
  auto& s = r->list_sweeps;
  sql::Reset reset(s);
  s.bind(1, static_cast<std::int64_t>(limit));
  std::vector<SweepRecord> out;
  while (s.step()) {
    out.push_back(read_sweep(s));
    impl_->attach_unrecorded(out.back());
  }
  return out;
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

std::optional<std::string> SqliteStore::get_sweep_report(const std::string& id) const {
  auto r = impl_->reader();
  auto& s = r->get_report;
  sql::Reset reset(s);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

// --- maintenance -------------------------------------------------------------------------------
bool SqliteStore::integrity_check(std::vector<std::string>* problems) const {
  std::vector<std::string> found;
  {
    auto r = impl_->reader();
    const auto integrity = sql::query_texts(r->conn, "PRAGMA integrity_check");
    if (integrity.size() != 1 || integrity[0] != "ok") found = integrity;
    sql::Statement s(r->conn, "PRAGMA foreign_key_check", false);
    sql::Reset reset(s);
    while (s.step())
      found.push_back("foreign key violation in " + s.text(0) + " rowid " + s.text(1) + " -> " + s.text(2));
  }
  // The free-text index against its content: FTS5's check is spelled as an INSERT (it changes
  // nothing), so it runs on the writer.
  try {
    impl_->enqueue<void>([](Writer& w) { w.conn.exec("INSERT INTO run_text (run_text) VALUES ('integrity-check')"); })
        .get();
  } catch (const std::exception& e) {
    found.push_back(std::string("run_text: ") + e.what());
  }
  if (problems) *problems = found;
  return found.empty();
}

void SqliteStore::flush() {
  impl_->enqueue<void>([](Writer&) {}).get();
}

void SqliteStore::optimize() {
  impl_->enqueue<void>([](Writer& w) { w.conn.exec("ANALYZE"); }).get();
}

WriterStats SqliteStore::writer_stats() const {
  std::lock_guard lock(impl_->queue_mutex);
  WriterStats s = impl_->stats;
  s.queued = impl_->queue.size();
  s.unrecorded = impl_->unrecorded_count;
  s.lost_results = impl_->lost_results;
  return s;
}

int SqliteStore::schema_version() const { return impl_->schema_version; }
const std::string& SqliteStore::path() const { return impl_->path; }

}  // namespace eelab::db
