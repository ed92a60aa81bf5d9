#include "db/internal/sqlite.hpp"

#include <utility>

namespace eelab::db::sql {

void throw_error(sqlite3* db, int rc, std::string_view context) {
  std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if (db && sqlite3_extended_errcode(db) != 0) rc = sqlite3_extended_errcode(db);
  if (!context.empty()) msg += " (in: " + std::string(context) + ")";
  throw DatabaseError(rc, msg);
}

Connection::Connection(const std::string& path, int flags) {
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_EXRESCODE, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    const int code = db_ ? sqlite3_extended_errcode(db_) : rc;
    close();
    throw DatabaseError(code, msg + " (opening " + path + ")");
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::~Connection() { close(); }

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    close();
    db_ = std::exchange(other.db_, nullptr);
  }
  return *this;
}

void Connection::close() noexcept {
  if (db_) {
    sqlite3_close_v2(db_);  // statements are finalized by their owners first
    db_ = nullptr;
  }
}

void Connection::exec(const char* sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw DatabaseError(sqlite3_extended_errcode(db_), msg + " (in: " + sql + ")");
  }
}

Statement::Statement(Connection& conn, std::string_view sql, bool persistent) {
  const int rc = sqlite3_prepare_v3(conn.get(), sql.data(), static_cast<int>(sql.size()),
                                    persistent ? SQLITE_PREPARE_PERSISTENT : 0, &stmt_, nullptr);
  if (rc != SQLITE_OK) throw_error(conn.get(), rc, sql);
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = std::exchange(other.stmt_, nullptr);
  }
  return *this;
}

namespace {
void check_bind(sqlite3_stmt* s, int rc) {
  if (rc != SQLITE_OK) throw_error(sqlite3_db_handle(s), rc, sqlite3_sql(s));
}
}  // namespace

Statement& Statement::bind_null(int i) {
  check_bind(stmt_, sqlite3_bind_null(stmt_, i));
  return *this;
}
Statement& Statement::bind(int i, std::int64_t v) {
  check_bind(stmt_, sqlite3_bind_int64(stmt_, i, v));
  return *this;
}
Statement& Statement::bind(int i, double v) {
  check_bind(stmt_, sqlite3_bind_double(stmt_, i, v));
  return *this;
}
Statement& Statement::bind(int i, std::string_view v) {
  check_bind(stmt_, sqlite3_bind_text64(stmt_, i, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}
Statement& Statement::bind_blob(int i, const void* data, std::size_t size) {
  // A zero-length blob must still be a blob, not NULL.
  static const char empty = 0;
  check_bind(stmt_, sqlite3_bind_blob64(stmt_, i, size ? data : &empty, size, SQLITE_TRANSIENT));
  return *this;
}
Statement& Statement::bind(int i, const Value& v) {
  switch (v.index()) {
    case 0: return bind_null(i);
    case 1: return bind(i, std::get<std::int64_t>(v));
    case 2: return bind(i, std::get<double>(v));
    default: return bind(i, std::string_view(std::get<std::string>(v)));
  }
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqlite3* db = sqlite3_db_handle(stmt_);
  std::string text = sqlite3_sql(stmt_) ? sqlite3_sql(stmt_) : "";
  sqlite3_reset(stmt_);
  throw_error(db, rc, text);
}

void Statement::run() {
  Reset r(*this);
  while (step()) {
  }
}

void Statement::reset() noexcept {
  if (stmt_) {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
}

std::string Statement::text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(p, static_cast<std::size_t>(n)) : std::string();
}
std::optional<std::string> Statement::opt_text(int col) const {
  if (is_null(col)) return std::nullopt;
  return text(col);
}
std::optional<double> Statement::opt_real(int col) const {
  if (is_null(col)) return std::nullopt;
  return real(col);
}
std::optional<std::int64_t> Statement::opt_int64(int col) const {
  if (is_null(col)) return std::nullopt;
  return int64(col);
}
std::vector<unsigned char> Statement::blob(int col) const {
  const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::vector<unsigned char>(p, p + n) : std::vector<unsigned char>();
}
Value Statement::value(int col) const {
  switch (sqlite3_column_type(stmt_, col)) {
    case SQLITE_NULL: return std::monostate{};
    case SQLITE_INTEGER: return int64(col);
    case SQLITE_FLOAT: return real(col);
    default: return text(col);
  }
}

Transaction::Transaction(Connection& conn, Mode mode) : conn_(conn) {
  conn_.exec(mode == Mode::immediate ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED");
}
Transaction::~Transaction() {
  if (open_) sqlite3_exec(conn_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
}
void Transaction::commit() {
  conn_.exec("COMMIT");
  open_ = false;
}

Savepoint::Savepoint(Connection& conn) : conn_(conn) { conn_.exec("SAVEPOINT w"); }
Savepoint::~Savepoint() {
  if (open_) sqlite3_exec(conn_.get(), "ROLLBACK TO w; RELEASE w", nullptr, nullptr, nullptr);
}
void Savepoint::release() {
  conn_.exec("RELEASE w");
  open_ = false;
}

Value query_value(Connection& conn, const char* sql) {
  Statement s(conn, sql, false);
  Reset r(s);
  return s.step() ? s.value(0) : Value{};
}

std::vector<std::string> query_texts(Connection& conn, const char* sql) {
  Statement s(conn, sql, false);
  Reset r(s);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

}  // namespace eelab::db::sql
