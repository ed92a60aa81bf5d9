#pragma once
// Errors of the run store. Every one derives from StoreError; the HTTP layer maps them:
//   InputError (QueryError, ValidationError) -> 400 / 422 problem document (field, value, limit)
//   NotFoundError -> 404, ConflictError (IdempotencyConflict) -> 409, OpenError -> startup failure,
//   DatabaseError -> 500 (503 when busy()).

#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

namespace eelab::db {

struct RunRecord;

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input to the store. `field` names the parameter (e.g. "sort", "cursor", "tags[2]"),
// `value` is the value given (as text) and `limit` the rule it broke.
class InputError : public StoreError {
 public:
  InputError(std::string field, std::string value, std::string limit);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& limit() const { return limit_; }

 private:
  std::string field_, value_, limit_;
};

// A list query that cannot be answered: unknown sort field or filter, bad cursor, limit > 500...
class QueryError : public InputError {
 public:
  using InputError::InputError;
};

// A write whose content is invalid: a tag too long, a status that is not terminal, JSON that
// does not parse, a samples table whose size does not match its columns...
class ValidationError : public InputError {
 public:
  using InputError::InputError;
};

class NotFoundError : public StoreError {
 public:
  NotFoundError(std::string kind, std::string id);
  const std::string& kind() const { return kind_; }  // "run" or "sweep"
  const std::string& id() const { return id_; }

 private:
  std::string kind_, id_;
};

// A write that contradicts the stored state, e.g. finishing a run that already finished.
class ConflictError : public StoreError {
 public:
  using StoreError::StoreError;
};

// create_run with an idempotency key that an existing run already has. existing() is that
// run: the caller compares request hashes and answers with it (or with 409/422).
class IdempotencyConflict : public ConflictError {
 public:
  explicit IdempotencyConflict(RunRecord existing);
  const RunRecord& existing() const { return *existing_; }

 private:
  std::shared_ptr<const RunRecord> existing_;  // shared: exceptions must be cheap to copy
};

// The file cannot be used as a run store. It is never modified in any of these cases.
class OpenError : public StoreError {
 public:
  enum class Reason {
    not_found,         // no file and StoreOptions::create is false
    not_a_database,    // not an SQLite file (bad header)
    corrupt,           // an SQLite file that fails its checks
    schema_too_new,    // written by a newer eelab (PRAGMA user_version above ours)
    foreign_database,  // a valid SQLite database that is not an eelab run store
    io,                // cannot open, lock, or switch to WAL
    locked,            // another process has the store open (its lock file <path>.lock is held)
    unsupported,       // a PostgreSQL URL given to an eelab built without PostgreSQL
    connect,           // the PostgreSQL server cannot be reached or refuses the connection
    module,            // the PostgreSQL module (eelab-postgres.so) is missing, cannot be loaded or
                       // belongs to another build (db/internal/postgres_loader.hpp)
  };
  OpenError(Reason reason, std::string path, const std::string& detail);
  Reason reason() const { return reason_; }
  const std::string& path() const { return path_; }

 private:
  Reason reason_;
  std::string path_;
};
const char* to_string(OpenError::Reason reason);

// A store failure that is not the caller's fault (I/O error, disk full, busy for longer than
// the busy timeout, the database server gone...).
class DatabaseError : public StoreError {
 public:
  // SQLite's: `code` is its extended result code.
  DatabaseError(int code, const std::string& message);
  // Another backend's: its message, the cause in words (as cause() below) and whether a retry
  // may succeed.
  DatabaseError(const std::string& message, std::string cause, bool busy);
  int code() const { return code_; }   // SQLite's extended result code; 0 for other backends
  bool busy() const { return busy_; }  // worth retrying (HTTP 503 with a short Retry-After)
  // What went wrong, in words for a run's message or a problem's title: "the disk or the
  // store's size limit is full", "the database is read-only", "the write lock was held by
  // another connection for longer than the busy timeout", "a value is too big", ...
  const std::string& cause() const { return cause_; }

 private:
  int code_ = 0;
  bool busy_ = false;
  std::string cause_;
};

// The message of a run that ended `status` but whose result could not be stored because of
// `error`: "failed: the run ended <status> but its result could not be stored: <cause> (<what>)".
std::string unstored_result_message(const std::string& status, std::exception_ptr error);

}  // namespace eelab::db
