#pragma once
// The writer of the SQLite store: one thread that owns the write connection's prepared
// statements (Writer) and takes writes (Task) from a bounded queue (a caller blocks while it is
// full). It commits a transaction per batch of queued writes, each write in its own savepoint,
// and keeps a write's promise until its batch has committed (see db/sqlite_store.hpp for what a
// caller sees). It also keeps the failures the store could not write (a finished run recorded
// failed, a sweep's final status: Unrecorded, UnrecordedSweep), which reads show and which it
// retries every retry_interval until the store takes them. Internal to db/ (includes sqlite3.h).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "db/internal/sqlite.hpp"
#include "db/records.hpp"
#include "db/sqlite_store.hpp"

namespace eelab::db::detail {

// True when the connection has no open transaction (SQLite rolled it back after an error).
bool rolled_back(sql::Connection& c);
bool is_database_error(std::exception_ptr e);

// The write connection's prepared statements: only the writer thread touches them.
struct Writer {
  sql::Connection& conn;
  sql::Statement get_run, status_of, by_key, sweep_exists, insert_run, insert_doc, insert_tag, delete_tags, set_tags,
      set_note, mark_running, finish, finish_doc, put_samples, delete_run, cancel_runs, cancel_sweeps, insert_sweep,
      update_sweep, get_sweep, put_report, final_sweep;

  explicit Writer(sql::Connection& c);  // throws DatabaseError

  RunRecord load(const std::string& id);
  // For a write that matched no row: NotFoundError, or ConflictError naming the status.
  [[noreturn]] void refuse(const std::string& id, const char* wanted);
  void write_tags(const std::string& id, const std::vector<std::string>& tags);
  // A run recorded `failed` without result, summary or samples (its result could not be stored).
  // No change when the run has finished meanwhile or is gone.
  void write_failure(const std::string& id, const std::string& finished_at, const std::string& message);
};

// A write queued to the writer thread. It runs inside its batch's transaction, in its own
// savepoint; its promise is kept until the batch has committed.
class Task {
 public:
  virtual ~Task() = default;
  virtual bool execute(Writer& w) = 0;                       // false: it failed (error kept), roll it back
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
  // Called (on the writer) once the write has committed, before its future resolves.
  std::function<void()> on_committed;

  void deliver(std::exception_ptr batch_error) override {
    if (on_store_error && (batch_error || is_database_error(error_)))
      on_store_error(batch_error ? batch_error : error_);
    if (on_committed && !error_ && !batch_error) on_committed();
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

// A finished run whose failure record is not written yet: shown by reads, retried by the writer.
struct Unrecorded {
  std::string finished_at, message;
};
// A sweep's final status that could not be written (kept and retried the same way).
struct UnrecordedSweep {
  std::string status, updated_at;
  std::optional<std::string> message;
};

class WriteQueue {
 public:
  struct Options {
    std::size_t queue_capacity = 1;
    std::size_t max_batch = 1;
    std::chrono::milliseconds retry_interval{1000};
  };

  // Prepares the statements on `conn` (which outlives the queue; throws DatabaseError).
  void open(sql::Connection& conn, Options options);
  // Starts the writer thread (after open()).
  void start();

  template <class R, class F>
  std::future<R> enqueue(F fn, std::function<void()> on_committed = {}) {
    auto task = std::make_unique<TaskImpl<R, F>>(std::move(fn));
    task->on_committed = std::move(on_committed);
    auto fut = task->future();
    push(std::move(task));
    return fut;
  }
  // Blocks while the queue is full; throws StoreError once the queue is stopping.
  void push(std::unique_ptr<Task> task);

  // Runs what is queued, stops the thread and waits for it.
  void stop() noexcept;
  // After stop(): refreshes the planner's statistics and finalizes the statements.
  void close() noexcept;

  WriterStats stats() const;  // all but lost_results, which the store counts

  // --- failures not written yet (called on the writer thread) ------------------------------
  void keep_unrecorded(const std::string& id, Unrecorded u);
  void keep_unrecorded_sweep(const std::string& id, UnrecordedSweep u);
  // --- and their views for reads (any thread) ----------------------------------------------
  std::size_t unrecorded_count() const { return unrecorded_count_; }
  std::optional<Unrecorded> unrecorded_run(const std::string& id) const;
  void attach_unrecorded(SweepRecord& r) const;

 private:
  void writer_loop();
  void run_batch(std::vector<std::unique_ptr<Task>>& batch);
  void retry_unrecorded() noexcept;  // on the writer: the kept failures in one transaction

  sql::Connection* conn_ = nullptr;
  Options options_;
  std::unique_ptr<Writer> writer_;
  std::thread thread_;

  mutable std::mutex queue_mutex_;
  std::condition_variable work_ready_, space_ready_;
  std::deque<std::unique_ptr<Task>> queue_;
  bool stopping_ = false;
  WriterStats stats_;                      // guarded by queue_mutex_
  std::size_t writes_since_optimize_ = 0;  // writer thread only

  mutable std::mutex unrecorded_mutex_;
  std::map<std::string, Unrecorded> unrecorded_;              // guarded by unrecorded_mutex_
  std::map<std::string, UnrecordedSweep> unrecorded_sweeps_;  // guarded by unrecorded_mutex_
  std::atomic<std::size_t> unrecorded_count_{0};
  std::chrono::steady_clock::time_point next_retry_;  // writer thread only
};

}  // namespace eelab::db::detail
