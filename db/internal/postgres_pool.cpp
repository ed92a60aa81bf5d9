// The connection pool of the PostgreSQL store (see db/internal/postgres_pool.hpp).
#include "db/internal/postgres_pool.hpp"

#include "db/errors.hpp"

namespace eelab::db::detail::pg {

// A libpqxx exception as the store's error (db/errors.hpp); rethrows the store's own.
[[noreturn]] void rethrow_as_store_error() {
  try {
    throw;
  } catch (const StoreError&) {
    throw;
  } catch (const pqxx::broken_connection& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "the database server cannot be reached", true);
  } catch (const pqxx::sql_error& e) {
    const std::string state = e.sqlstate();
    const std::string what = "PostgreSQL error " + state + ": " + e.what();
    if (state == "40001" || state == "40P01" || state == "55P03" || state == "57014")
      throw DatabaseError(what, "the write conflicted with another transaction or waited too long", true);
    if (state == "53100") throw DatabaseError(what, "the disk or the store's size limit is full", false);
    if (state == "25006") throw DatabaseError(what, "the database is read-only", false);
    if (state == "54000" || state == "54001")
      throw DatabaseError(what, "a value is larger than the store's limit", false);
    if (state.rfind("08", 0) == 0 || state.rfind("57P", 0) == 0 || state == "53300")
      throw DatabaseError(what, "the database server cannot be reached or refuses connections", true);
    if (state.rfind("23", 0) == 0) throw DatabaseError(what, "the write conflicts with the stored data", false);
    throw DatabaseError(what, "a database error", false);
  } catch (const pqxx::in_doubt_error& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "the connection was lost during a commit", true);
  } catch (const pqxx::failure& e) {
    throw DatabaseError(std::string("PostgreSQL: ") + e.what(), "a database error", false);
  }
}

void ConnectionPool::configure(std::string url, std::size_t max_connections,
                               std::chrono::milliseconds acquire_timeout) {
  url_ = std::move(url);
  max_connections_ = max_connections;
  acquire_timeout_ = acquire_timeout;
}

ConnectionPool::Lease ConnectionPool::acquire() {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, acquire_timeout_, [&] { return !idle_.empty() || open_ < max_connections_; }))
    throw DatabaseError("PostgreSQL: no pooled connection free within the acquire timeout",
                        "every connection to the database is busy", true);
  if (!idle_.empty()) {
    auto c = std::move(idle_.back());
    idle_.pop_back();
    return Lease(*this, std::move(c));
  }
  ++open_;
  lock.unlock();
  try {
    return Lease(*this, std::make_unique<pqxx::connection>(url_));
  } catch (...) {
    {
      std::lock_guard relock(mutex_);
      --open_;
    }
    ready_.notify_one();
    rethrow_as_store_error();
  }
}

void ConnectionPool::give_back(std::unique_ptr<pqxx::connection> c) {
  {
    std::lock_guard lock(mutex_);
    if (c && c->is_open()) idle_.push_back(std::move(c));
    else --open_;
  }
  ready_.notify_one();
}

}  // namespace eelab::db::detail::pg
