#pragma once
// `--db` (or EELAB_DB) to a store: "postgresql://…" or "postgres://…" opens the PostgreSQL
// backend (when built with it), anything else is the path of a SQLite file.

#include <memory>
#include <string>

#include "db/store.hpp"

namespace eelab::db {

bool is_postgres_url(const std::string& target);
// A URL without its password, for messages and logs.
std::string redacted_url(const std::string& url);
// Throws OpenError when the store cannot be used (the message names the target without its
// password).
std::unique_ptr<Store> open_store(const std::string& target);

}  // namespace eelab::db
