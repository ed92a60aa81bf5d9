#pragma once
// The PostgreSQL backend's schema and its forward migrations (db/postgres_store.hpp). The
// version is the one row of eelab_schema; each migration runs in its own transaction under an
// advisory lock, so several processes opening a fresh database at once migrate it once.

#include <pqxx/connection>

namespace eelab::db::detail {

int postgres_latest_schema_version();
// Migrates the database forward; returns its version. Throws OpenError(schema_too_new) for a
// database written by a newer eelab and OpenError(foreign_database) for one that has a `runs`
// table but is not an eelab store.
int postgres_migrate(pqxx::connection& connection);

}  // namespace eelab::db::detail
