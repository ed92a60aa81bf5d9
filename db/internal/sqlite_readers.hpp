#pragma once
// The reader pool of the SQLite store: read-only connections to the store's file (WAL, so they
// never wait for the writer), each with its own prepared statements and a small cache of list
// queries by SQL text. Connections are opened on demand up to a maximum and handed out one per
// thread at a time as a Lease, which gives the connection back when it goes out of scope; a
// caller waits while every connection is leased. Internal to db/ (includes sqlite3.h).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "db/internal/sqlite.hpp"

namespace eelab::db::detail {

// One reader connection with its statements.
struct Reader {
  sql::Connection conn;
  sql::Statement get_run, get_samples, get_sweep, list_sweeps, get_report;
  std::unordered_map<std::string, sql::Statement> cache;  // list queries by SQL text
  sql::Statement data_version;                            // PRAGMA data_version (SqliteStore::list_version)
  std::int64_t seen_data_version = -1;                    // its value at this connection's last list_version()

  Reader(const std::string& path, std::chrono::milliseconds busy);
  sql::Statement& cached(const std::string& text);
};

class ReaderPool {
 public:
  class Lease {
   public:
    Lease(const ReaderPool& pool, std::unique_ptr<Reader> r) : pool_(pool), r_(std::move(r)) {}
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Reader* operator->() { return r_.get(); }
    Reader& operator*() { return *r_; }

   private:
    const ReaderPool& pool_;
    std::unique_ptr<Reader> r_;
  };

  // Before the first lease: the file, SQLite's busy timeout and the most connections open at once.
  void configure(std::string path, std::chrono::milliseconds busy_timeout, std::size_t max_readers);
  // An idle connection, a new one when fewer than the maximum are open, or waits for one.
  Lease lease() const;
  // Closes the idle connections; called once every lease has been returned.
  void close();

 private:
  std::string path_;
  std::chrono::milliseconds busy_timeout_{0};
  std::size_t max_readers_ = 1;
  mutable std::mutex mutex_;
  mutable std::condition_variable ready_;
  mutable std::vector<std::unique_ptr<Reader>> idle_;
  mutable std::size_t open_ = 0;
};

}  // namespace eelab::db::detail
