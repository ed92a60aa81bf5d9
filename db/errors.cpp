#include "db/errors.hpp"

#include <sqlite3.h>

#include "db/records.hpp"

namespace eelab::db {

InputError::InputError(std::string field, std::string value, std::string limit)
    : StoreError(field + ": " + limit + " (got \"" + value + "\")"), field_(std::move(field)), value_(std::move(value)),
      limit_(std::move(limit)) {}

NotFoundError::NotFoundError(std::string kind, std::string id)
    : StoreError("no " + kind + " with id \"" + id + "\""), kind_(std::move(kind)), id_(std::move(id)) {}

IdempotencyConflict::IdempotencyConflict(RunRecord existing)
    : ConflictError("idempotency key \"" + existing.idempotency_key.value_or("") + "\" is already used by run " +
                    existing.id),
      existing_(std::make_shared<const RunRecord>(std::move(existing))) {}

const char* to_string(OpenError::Reason reason) {
  switch (reason) {
    case OpenError::Reason::not_found: return "not_found";
    case OpenError::Reason::not_a_database: return "not_a_database";
    case OpenError::Reason::corrupt: return "corrupt";
    case OpenError::Reason::schema_too_new: return "schema_too_new";
    case OpenError::Reason::foreign_database: return "foreign_database";
    case OpenError::Reason::io: return "io";
    case OpenError::Reason::locked: return "locked";
    case OpenError::Reason::unsupported: return "unsupported";
    case OpenError::Reason::connect: return "connect";
    case OpenError::Reason::module: return "module";
  }
  return "unknown";
}

OpenError::OpenError(Reason reason, std::string path, const std::string& detail)
    : StoreError("cannot open run store " + path + ": " + detail), reason_(reason), path_(std::move(path)) {}

namespace {
std::string sqlite_cause(int code) {
  switch (code & 0xff) {
    case SQLITE_FULL: return "the disk or the store's size limit is full";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "the database's write lock was held by another connection for longer than the busy timeout";
    case SQLITE_READONLY: return "the database is read-only";
    case SQLITE_TOOBIG: return "a value is larger than the store's limit";
    case SQLITE_IOERR: return "an I/O error (a read-only or failing file system?)";
    case SQLITE_CANTOPEN: return "a file of the database cannot be opened";
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB: return "the database file is damaged";
    case SQLITE_CONSTRAINT: return "the write conflicts with the stored data";
  }
  return "a database error";
}
}  // namespace

DatabaseError::DatabaseError(int code, const std::string& message)
    : StoreError("SQLite error " + std::to_string(code) + ": " + message), code_(code),
      busy_((code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED), cause_(sqlite_cause(code)) {}

std::string unstored_result_message(const std::string& status, std::exception_ptr error) {
  std::string cause = "a store error", what;
  try {
    std::rethrow_exception(error);
  } catch (const DatabaseError& e) {
    cause = e.cause();
    what = e.what();
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  return "failed: the run ended " + status + " but its result could not be stored: " + cause +
         (what.empty() ? std::string() : " (" + what + ")");
}

DatabaseError::DatabaseError(const std::string& message, std::string cause, bool busy)
    : StoreError(message), busy_(busy), cause_(std::move(cause)) {}

}  // namespace eelab::db
