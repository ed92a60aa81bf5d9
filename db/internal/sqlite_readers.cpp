// The reader pool of the SQLite store (see db/internal/sqlite_readers.hpp).
#include "db/internal/sqlite_readers.hpp"

#include "db/internal/sqlite_rows.hpp"

namespace eelab::db::detail {

Reader::Reader(const std::string& path, std::chrono::milliseconds busy) : conn(path, SQLITE_OPEN_READWRITE) {
  sqlite3_busy_timeout(conn.get(), static_cast<int>(busy.count()));
  // Readers map the file (shared by all of them through the OS page cache).
  conn.exec("PRAGMA query_only = ON; PRAGMA cache_size = -16000; PRAGMA mmap_size = 1073741824;");
  get_run = sql::Statement(conn, get_run_sql());
  get_samples = sql::Statement(conn, "SELECT columns, row_count, data FROM samples WHERE run_id = ?");
  get_sweep = sql::Statement(conn, std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE id = ?");
  list_sweeps = sql::Statement(
      conn, std::string("SELECT ") + kSweepColumns + " FROM sweeps ORDER BY created_at DESC, id DESC LIMIT ?");
  get_report = sql::Statement(conn, "SELECT report FROM sweep_reports WHERE sweep_id = ?");
  data_version = sql::Statement(conn, "PRAGMA data_version");
}

sql::Statement& Reader::cached(const std::string& text) {
  auto it = cache.find(text);
  if (it != cache.end()) return it->second;
  if (cache.size() >= 256) cache.clear();  // the whitelist keeps the variety small
  return cache.emplace(text, sql::Statement(conn, text)).first->second;
}

ReaderPool::Lease::~Lease() {
  {
    std::lock_guard lock(pool_.mutex_);
    if (r_) pool_.idle_.push_back(std::move(r_));
  }
  pool_.ready_.notify_one();
}

void ReaderPool::configure(std::string path, std::chrono::milliseconds busy_timeout, std::size_t max_readers) {
  path_ = std::move(path);
  busy_timeout_ = busy_timeout;
  max_readers_ = max_readers;
}

ReaderPool::Lease ReaderPool::lease() const {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [&] { return !idle_.empty() || open_ < max_readers_; });
  if (!idle_.empty()) {
    auto r = std::move(idle_.back());
    idle_.pop_back();
    return Lease(*this, std::move(r));
  }
  ++open_;
  lock.unlock();
  try {
    return Lease(*this, std::make_unique<Reader>(path_, busy_timeout_));
  } catch (...) {
    std::lock_guard relock(mutex_);
    --open_;
    ready_.notify_one();
    throw;
  }
}

void ReaderPool::close() {
  std::lock_guard lock(mutex_);
  idle_.clear();
}

}  // namespace eelab::db::detail
