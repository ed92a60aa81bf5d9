#include "db/open_store.hpp"

#include "db/sqlite_store.hpp"
#ifdef EELAB_WITH_POSTGRES
#include "db/internal/postgres_loader.hpp"
#include "db/postgres_store.hpp"  // the class only (PostgresStore -> Store, JobQueue); its code is in the module
#endif

namespace eelab::db {

namespace {

#ifdef EELAB_WITH_POSTGRES
PostgresStore* open_postgres(const std::string& url) { return detail::postgres_module(redacted_url(url)).open(url); }
#endif

}  // namespace

std::unique_ptr<Store> open_store(const std::string& target) {
#ifdef EELAB_WITH_POSTGRES
  if (is_postgres_url(target)) return std::unique_ptr<Store>(open_postgres(target));
#endif
  if (is_postgres_url(target))
    throw OpenError(OpenError::Reason::unsupported, redacted_url(target),
                    "this eelab was built without PostgreSQL support");
  return std::make_unique<SqliteStore>(SqliteStore::open(target));
}

std::unique_ptr<JobQueue> open_job_queue(const std::string& url) {
  if (!is_postgres_url(url))
    throw OpenError(OpenError::Reason::unsupported, url,
                    "workers share a PostgreSQL store (--db postgresql://…); a SQLite file has no shared queue");
#ifdef EELAB_WITH_POSTGRES
  return std::unique_ptr<JobQueue>(open_postgres(url));
#else
  throw OpenError(OpenError::Reason::unsupported, redacted_url(url), "this eelab was built without PostgreSQL support");
#endif
}

}  // namespace eelab::db
