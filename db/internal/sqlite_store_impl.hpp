#pragma once
// The state of one SQLite store (SqliteStore::Impl), shared by the files that implement it:
// db/sqlite_store.cpp (opening, the writes) and db/sqlite_store_reads.cpp (the reads). It holds
// the write connection with its writer (db/internal/sqlite_writer), the reader pool
// (db/internal/sqlite_readers), the progress of running runs (memory only) and the lock file.
// Internal to db/ (includes sqlite3.h).

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "db/internal/codec.hpp"
#include "db/internal/sqlite.hpp"
#include "db/internal/sqlite_readers.hpp"
#include "db/internal/sqlite_writer.hpp"
#include "db/sqlite_store.hpp"

namespace eelab::db {

struct SqliteStore::Impl {
  std::string path;
  StoreOptions options;
  int schema_version = 0;
  detail::IdGenerator ids;

  sql::Connection write_conn;
  detail::WriteQueue writes;
  detail::ReaderPool readers;

  mutable std::mutex progress_mutex;
  std::unordered_map<std::string, RunProgress> progress;
  std::atomic<std::uint64_t> lost_results{0};
  std::atomic<std::uint64_t> list_generation{0};  // SqliteStore::list_version

  class FinishTask;  // finish_run's write (below)

  int lock_fd = -1;  // flock()ed "<path>.lock" (StoreOptions::exclusive)

  ~Impl() {
    stop();
    if (lock_fd >= 0) ::close(lock_fd);  // after every connection has closed
  }

  template <class R, class F>
  std::future<R> enqueue(F fn, std::function<void()> on_committed = {}) {
    return writes.enqueue<R>(std::move(fn), std::move(on_committed));
  }
  EventHub events;  // Store::subscribe: published on the writer after each commit
  void publish(StoreEvent::Kind kind, std::string id, std::string status) {
    if (!events.empty()) events.publish(StoreEvent{kind, std::move(id), std::move(status)});
  }
  void push(std::unique_ptr<detail::Task> task) { writes.push(std::move(task)); }
  void keep_unrecorded(const std::string& id, detail::Unrecorded u) { writes.keep_unrecorded(id, std::move(u)); }
  void keep_unrecorded_sweep(const std::string& id, detail::UnrecordedSweep u) {
    writes.keep_unrecorded_sweep(id, std::move(u));
  }
  void attach_unrecorded(SweepRecord& r) const { writes.attach_unrecorded(r); }

  void stop() noexcept {
    writes.stop();
    readers.close();  // every lease has been returned: the store is being destroyed
    writes.close();
    write_conn.close();
  }

  detail::ReaderPool::Lease reader() const { return readers.lease(); }

  void attach_progress(RunRecord& r) const {
    if (r.status != RunState::running && r.status != RunState::queued) return;
    if (auto u = writes.unrecorded_run(r.id)) {  // a finished run whose failure the store has not taken yet
      r.status = RunState::failed;
      r.finished_at = u->finished_at;
      r.message = u->message;
      r.progress.reset();
      return;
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

}  // namespace eelab::db
