#pragma once
// Thin RAII wrappers over the SQLite C API: a connection, a prepared statement, a transaction
// and a savepoint. Internal to db/ (this header includes sqlite3.h; the public ones do not).
// Every failure throws DatabaseError with SQLite's message and the statement's text.

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "db/errors.hpp"

namespace eelab::db::sql {

[[noreturn]] void throw_error(sqlite3* db, int rc, std::string_view context);

class Connection {
 public:
  Connection() = default;
  // flags: SQLITE_OPEN_* (NOMUTEX and EXRESCODE are added). Throws DatabaseError.
  Connection(const std::string& path, int flags);
  ~Connection();
  Connection(Connection&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* get() const { return db_; }
  explicit operator bool() const { return db_ != nullptr; }
  void exec(const char* sql);  // one or more statements without results
  std::int64_t changes() const { return sqlite3_changes64(db_); }
  void close() noexcept;

 private:
  sqlite3* db_ = nullptr;
};

using Value = std::variant<std::monostate, std::int64_t, double, std::string>;

class Statement {
 public:
  Statement() = default;
  Statement(Connection& conn, std::string_view sql, bool persistent = true);
  ~Statement();
  Statement(Statement&& other) noexcept : stmt_(other.stmt_) { other.stmt_ = nullptr; }
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters count from 1.
  Statement& bind_null(int i);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind_blob(int i, const void* data, std::size_t size);
  Statement& bind(int i, const Value& v);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  bool step();            // true: a row is ready; false: done. Throws on error.
  void run();             // step() to completion (no rows expected), then reset()
  void reset() noexcept;  // ends the statement (and its read) and clears the bindings

  // Columns count from 0.
  bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::int64_t int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string text(int col) const;
  std::optional<std::string> opt_text(int col) const;
  std::optional<double> opt_real(int col) const;
  std::optional<std::int64_t> opt_int64(int col) const;
  std::vector<unsigned char> blob(int col) const;
  Value value(int col) const;
  const char* sql() const { return sqlite3_sql(stmt_); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

// Resets a statement when the scope ends, so that no read outlives its use.
class Reset {
 public:
  explicit Reset(Statement& s) : s_(s) {}
  ~Reset() { s_.reset(); }
  Reset(const Reset&) = delete;
  Reset& operator=(const Reset&) = delete;

 private:
  Statement& s_;
};

// BEGIN (IMMEDIATE for writers, DEFERRED for readers) ... COMMIT; rolls back unless committed.
class Transaction {
 public:
  enum class Mode { deferred, immediate };
  explicit Transaction(Connection& conn, Mode mode = Mode::immediate);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& conn_;
  bool open_ = true;
};

// SAVEPOINT inside a transaction: release() keeps its changes, the destructor otherwise
// rolls back to it (and releases it).
class Savepoint {
 public:
  explicit Savepoint(Connection& conn);
  ~Savepoint();
  Savepoint(const Savepoint&) = delete;
  Savepoint& operator=(const Savepoint&) = delete;
  void release();

 private:
  Connection& conn_;
  bool open_ = true;
};

// First column of the first row of `sql`, for PRAGMAs and counts.
Value query_value(Connection& conn, const char* sql);
std::vector<std::string> query_texts(Connection& conn, const char* sql);

}  // namespace eelab::db::sql
