#pragma once
// `--db` (or EELAB_DB) to a store: "postgresql://…" or "postgres://…" opens the PostgreSQL
// backend (when built with it: the module eelab-postgres.so, loaded on the first such URL; see
// db/internal/postgres_module.hpp), anything else is the path of a SQLite file.

#include <memory>
#include <string>

#include "db/job_queue.hpp"
#include "db/store.hpp"

namespace eelab::db {

bool is_postgres_url(const std::string& target);
// A URL without its password, for messages and logs.
std::string redacted_url(const std::string& url);
// Throws OpenError when the store cannot be used (the message names the target without its
// password).
std::unique_ptr<Store> open_store(const std::string& target);
// The shared queue of a PostgreSQL store (db/job_queue.hpp); OpenError(unsupported) for
// anything else (a SQLite file has no workers).
std::unique_ptr<JobQueue> open_job_queue(const std::string& url);

}  // namespace eelab::db
