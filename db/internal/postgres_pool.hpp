#pragma once
// The connection pool of the PostgreSQL store: connections to the server opened on demand up to
// a maximum and handed out as a Lease (a caller waits up to the acquire timeout while every one
// is busy), and transact(), which runs a function in one transaction on a pooled connection and
// commits, turning libpqxx's exceptions into the store's errors (db/errors.hpp) with
// rethrow_as_store_error(). A broken connection is dropped, not given back. Internal to db/
// (includes libpqxx).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <pqxx/pqxx>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace eelab::db::detail::pg {

// The exception being handled as the store's error (db/errors.hpp); rethrows the store's own.
[[noreturn]] void rethrow_as_store_error();

class ConnectionPool {
 public:
  class Lease {
   public:
    Lease(ConnectionPool& pool, std::unique_ptr<pqxx::connection> c) : pool_(pool), c_(std::move(c)) {}
    ~Lease() { pool_.give_back(std::move(c_)); }
    pqxx::connection& operator*() { return *c_; }
    void drop() { c_.reset(); }  // broken: not back into the pool

   private:
    ConnectionPool& pool_;
    std::unique_ptr<pqxx::connection> c_;
  };

  // Before the first acquire(): the server's URL, the most connections open at once and how long
  // acquire() waits for one.
  void configure(std::string url, std::size_t max_connections, std::chrono::milliseconds acquire_timeout);

  // Throws DatabaseError (transient) when none is free within the timeout or the server refuses.
  Lease acquire();

  // Runs fn(tx) in one transaction on a pooled connection and commits; errors as db/errors.hpp.
  template <class F>
  auto transact(F fn) -> decltype(fn(std::declval<pqxx::work&>())) {
    Lease c = acquire();
    try {
      pqxx::work tx(*c);
      if constexpr (std::is_void_v<decltype(fn(tx))>) {
        fn(tx);
        tx.commit();
      } else {
        auto out = fn(tx);
        tx.commit();
        return out;
      }
    } catch (const pqxx::broken_connection&) {
      c.drop();
      rethrow_as_store_error();
    } catch (...) {
      rethrow_as_store_error();
    }
  }

 private:
  void give_back(std::unique_ptr<pqxx::connection> c);

  std::string url_;
  std::size_t max_connections_ = 1;
  std::chrono::milliseconds acquire_timeout_{0};
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::unique_ptr<pqxx::connection>> idle_;
  std::size_t open_ = 0;
};

}  // namespace eelab::db::detail::pg
