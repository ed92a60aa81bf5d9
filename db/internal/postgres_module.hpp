#pragma once
// The seam between eelab and its PostgreSQL backend, which is a module of its own:
// eelab-postgres.so (db/postgres_module.cpp and the db/postgres_*.cpp sources, linked with
// libpqxx), loaded with dlopen by db/internal/postgres_loader.cpp only when a postgresql:// store
// is opened. libpq brings some twenty shared libraries (Kerberos, LDAP, SASL, GnuTLS...) that the
// dynamic loader would otherwise map and relocate at every start of eelab, whatever the command
// (docs/benchmarks.md, "Issue 14 goal 2: start-up").
//
// The module exports one C symbol, kPostgresModuleEntry: a function that returns the table
// below. It carries its own copy of the store's common code (the eelab_db_common library:
// errors, records, codec...), so the executable exports nothing and any program linked with
// eelab_db (the tests too) can load it. Both sides are compiled from the same headers; `build`
// refuses a module of another build left next to the executable.

#include <string>

namespace eelab::db {
class PostgresStore;
}

namespace eelab::db::detail {

struct PostgresModule {
  const char* build;  // EELAB_STORE_BUILD of the module's build (version and commit)
  // PostgresStore::open(url) with the default options; throws OpenError as it does.
  PostgresStore* (*open)(const std::string& url);
};

inline constexpr const char* kPostgresModuleEntry = "eelab_postgres_module";
inline constexpr const char* kPostgresModuleFile = "eelab-postgres.so";
using PostgresModuleEntry = const PostgresModule* (*)();

}  // namespace eelab::db::detail
