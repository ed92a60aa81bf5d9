#pragma once
// Schema versions (PRAGMA user_version) and forward migrations; the checks made on a file
// before anything is written to it.

#include <string>
#include <vector>

#include "db/internal/sqlite.hpp"

namespace eelab::db::detail {

constexpr int kApplicationId = 0x45454C42;  // "EELB" in PRAGMA application_id

struct Migration {
  int version;  // user_version once applied (1, 2, ... in order)
  const char* description;
  const char* sql;  // never edited once released: add a new step instead
  // The step rewrites table definitions in sqlite_schema (writable_schema): migrate() bumps
  // schema_version, resets writable_schema (the connection reloads its schema) and runs
  // quick_check in the same transaction.
  bool edits_schema = false;
};
const std::vector<Migration>& migrations();
int latest_schema_version();

// Reads the header of a just-opened connection without writing anything: throws OpenError if
// the file is not an SQLite database, is corrupt (quick_check when `verify`), belongs to
// another application or has a newer schema. Returns its user_version (0 for a new file).
int inspect_database(sql::Connection& conn, const std::string& path, bool verify);

// Applies the steps above the current user_version up to `target`, each in its own
// transaction that also sets user_version.
void migrate(sql::Connection& conn, int target);

}  // namespace eelab::db::detail
