// The writer of the SQLite store (see db/internal/sqlite_writer.hpp): its statements, its queue
// and batches, and the retries of the failures it could not write.
#include "db/internal/sqlite_writer.hpp"

#include "db/internal/sqlite_rows.hpp"
#include "db/summary_columns.hpp"

namespace eelab::db::detail {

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

// --- the statements ----------------------------------------------------------------------------
Writer::Writer(sql::Connection& c)
    : conn(c), get_run(c, get_run_sql()), status_of(c, "SELECT status FROM runs WHERE id = ?"),
      by_key(c, "SELECT id FROM runs WHERE idempotency_key = ?"), sweep_exists(c, "SELECT 1 FROM sweeps WHERE id = ?"),
      insert_run(c,
                 "INSERT INTO runs (id, robot, status, created_at, version, request_hash, idempotency_key, "
                 "sweep_id, tags, note, " +
                     summary_column_list(Written::at_creation) +
                     ", seq) VALUES (?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?, " +
                     placeholders(summary_column_count(Written::at_creation)) +
                     ", (SELECT coalesce(max(seq), 0) + 1 FROM runs))"),
      insert_doc(c, "INSERT INTO run_documents (run_id, request, normalized_request) VALUES (?, ?, ?)"),
      insert_tag(c, "INSERT INTO run_tags (run_id, tag) VALUES (?, ?)"),
      delete_tags(c, "DELETE FROM run_tags WHERE run_id = ?"), set_tags(c, "UPDATE runs SET tags = ? WHERE id = ?"),
      set_note(c, "UPDATE runs SET note = ? WHERE id = ?"),
      mark_running(c, "UPDATE runs SET status = 'running', started_at = ? WHERE id = ? AND status = 'queued'"),
      finish(c, "UPDATE runs SET status = ?, finished_at = ?, message = ?, " +
                    summary_column_list(Written::at_finish, " = ?") +
                    " WHERE id = ? AND status IN ('queued', 'running')"),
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

RunRecord Writer::load(const std::string& id) {
  sql::Reset r(get_run);
  get_run.bind(1, id);
  if (!get_run.step()) throw NotFoundError("run", id);
  return read_run(get_run, true);
}

void Writer::refuse(const std::string& id, const char* wanted) {
  sql::Reset r(status_of);
  status_of.bind(1, id);
  if (!status_of.step()) throw NotFoundError("run", id);
  throw ConflictError("run " + id + " is " + status_of.text(0) + ", not " + wanted);
}

void Writer::write_tags(const std::string& id, const std::vector<std::string>& tags) {
  for (const auto& t : tags) insert_tag.bind(1, id).bind(2, t).run();
}

void Writer::write_failure(const std::string& id, const std::string& finished_at, const std::string& message) {
  const std::optional<double> none;
  finish.bind(1, std::string("failed")).bind(2, finished_at).bind(3, message);
  for (int i = 4; i <= 10; ++i) finish.bind(i, none);
  finish.bind(11, id).run();
}

// --- the queue ---------------------------------------------------------------------------------
void WriteQueue::open(sql::Connection& conn, Options options) {
  conn_ = &conn;
  options_ = options;
  writer_ = std::make_unique<Writer>(conn);
}

void WriteQueue::start() {
  thread_ = std::thread([this] { writer_loop(); });
}

void WriteQueue::push(std::unique_ptr<Task> task) {
  {
    std::unique_lock lock(queue_mutex_);
    space_ready_.wait(lock, [&] { return stopping_ || queue_.size() < options_.queue_capacity; });
    if (stopping_) throw StoreError("the run store is closed");
    queue_.push_back(std::move(task));
  }
  work_ready_.notify_one();
}

void WriteQueue::writer_loop() {
  std::vector<std::unique_ptr<Task>> batch;
  for (;;) {
    if (unrecorded_count_ > 0 && std::chrono::steady_clock::now() >= next_retry_) retry_unrecorded();
    {
      std::unique_lock lock(queue_mutex_);
      if (unrecorded_count_ > 0)  // wake for the next retry even without work
        work_ready_.wait_until(lock, next_retry_, [&] { return stopping_ || !queue_.empty(); });
      else work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty() || unrecorded_count_ > 0; });
      if (queue_.empty() && stopping_) {  // everything is written; one last try for the kept failures
        lock.unlock();
        if (unrecorded_count_ > 0) retry_unrecorded();
        return;
      }
      if (queue_.empty()) continue;
      while (!queue_.empty() && batch.size() < options_.max_batch) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    space_ready_.notify_all();
    run_batch(batch);
    writes_since_optimize_ += batch.size();
    batch.clear();
    if (writes_since_optimize_ >= 10'000) {  // keep the planner's statistics current as the store grows
      writes_since_optimize_ = 0;
      try {
        conn_->exec("PRAGMA optimize");
      } catch (...) {  // statistics only: a failure here loses nothing
      }
    }
  }
}

void WriteQueue::run_batch(std::vector<std::unique_ptr<Task>>& batch) {
  std::exception_ptr batch_error;
  std::uint64_t failed = 0;
  try {
    sql::Transaction tx(*conn_, sql::Transaction::Mode::immediate);
    for (auto& task : batch) {
      // After some errors (I/O, disk full) SQLite rolls the whole transaction back itself: the
      // rest of the batch must not run in autocommit, one statement at a time. It all fails.
      if (rolled_back(*conn_)) throw DatabaseError(SQLITE_ABORT, "the transaction was rolled back after a write error");
      sql::Savepoint sp(*conn_);
      if (task->execute(*writer_)) {
        sp.release();
      } else {
        ++failed;
      }
    }
    if (rolled_back(*conn_)) throw DatabaseError(SQLITE_ABORT, "the transaction was rolled back after a write error");
    tx.commit();
  } catch (...) {
    batch_error = std::current_exception();
  }
  {
    std::lock_guard lock(queue_mutex_);
    stats_.writes += batch.size();
    stats_.failed_writes += batch_error ? batch.size() : failed;
    if (!batch_error) ++stats_.batches;
  }
  for (auto& task : batch) task->deliver(batch_error);
}

void WriteQueue::stop() noexcept {
  {
    std::lock_guard lock(queue_mutex_);
    if (stopping_ && !thread_.joinable()) return;
    stopping_ = true;
  }
  work_ready_.notify_all();
  space_ready_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void WriteQueue::close() noexcept {
  if (writer_) {  // only a store that opened fully is written to here
    try {
      conn_->exec("PRAGMA optimize");
    } catch (...) {
    }
    writer_.reset();  // finalize the statements before the connection closes
  }
}

WriterStats WriteQueue::stats() const {
  std::lock_guard lock(queue_mutex_);
  WriterStats s = stats_;
  s.queued = queue_.size();
  s.unrecorded = unrecorded_count_;
  return s;
}

// --- failures not written yet ------------------------------------------------------------------
void WriteQueue::keep_unrecorded(const std::string& id, Unrecorded u) {
  next_retry_ = std::chrono::steady_clock::now() + options_.retry_interval;  // called on the writer
  {
    std::lock_guard lock(unrecorded_mutex_);
    unrecorded_[id] = std::move(u);
    unrecorded_count_ = unrecorded_.size() + unrecorded_sweeps_.size();
  }
  work_ready_.notify_one();  // the writer starts its retries
}

void WriteQueue::keep_unrecorded_sweep(const std::string& id, UnrecordedSweep u) {
  next_retry_ = std::chrono::steady_clock::now() + options_.retry_interval;  // called on the writer
  {
    std::lock_guard lock(unrecorded_mutex_);
    unrecorded_sweeps_[id] = std::move(u);
    unrecorded_count_ = unrecorded_.size() + unrecorded_sweeps_.size();
  }
  work_ready_.notify_one();
}

std::optional<Unrecorded> WriteQueue::unrecorded_run(const std::string& id) const {
  if (unrecorded_count_ == 0) return std::nullopt;
  std::lock_guard lock(unrecorded_mutex_);
  if (auto it = unrecorded_.find(id); it != unrecorded_.end()) return it->second;
  return std::nullopt;
}

void WriteQueue::attach_unrecorded(SweepRecord& r) const {
  if (unrecorded_count_ == 0 || (r.status != SweepState::queued && r.status != SweepState::running)) return;
  std::lock_guard lock(unrecorded_mutex_);
  if (auto it = unrecorded_sweeps_.find(r.id); it != unrecorded_sweeps_.end()) {
    r.status = parse_sweep_state(it->second.status).value_or(SweepState::failed);
    if (it->second.message) r.message = *it->second.message;
    r.updated_at = it->second.updated_at;
  }
}

void WriteQueue::retry_unrecorded() noexcept {
  std::map<std::string, Unrecorded> todo;
  std::map<std::string, UnrecordedSweep> todo_sweeps;
  {
    std::lock_guard lock(unrecorded_mutex_);
    todo = unrecorded_;
    todo_sweeps = unrecorded_sweeps_;
  }
  if (todo.empty() && todo_sweeps.empty()) return;
  try {
    sql::Transaction tx(*conn_, sql::Transaction::Mode::immediate);
    for (const auto& [id, u] : todo) writer_->write_failure(id, u.finished_at, u.message);
    for (const auto& [id, u] : todo_sweeps)
      writer_->final_sweep.bind(1, u.status).bind(2, u.message).bind(3, u.updated_at).bind(4, id).run();
    tx.commit();
  } catch (...) {
    next_retry_ = std::chrono::steady_clock::now() + options_.retry_interval;
    return;
  }
  std::lock_guard lock(unrecorded_mutex_);
  for (const auto& [id, u] : todo) {
    auto it = unrecorded_.find(id);
    if (it != unrecorded_.end() && it->second.message == u.message) unrecorded_.erase(it);
  }
  for (const auto& [id, u] : todo_sweeps) {
    auto it = unrecorded_sweeps_.find(id);
    if (it != unrecorded_sweeps_.end() && it->second.updated_at == u.updated_at) unrecorded_sweeps_.erase(it);
  }
  unrecorded_count_ = unrecorded_.size() + unrecorded_sweeps_.size();
}

}  // namespace eelab::db::detail
