#include "db/open_store.hpp"

#include "db/sqlite_store.hpp"
#ifdef EELAB_WITH_POSTGRES
#include "db/postgres_store.hpp"
#endif

namespace eelab::db {

std::string redacted_url(const std::string& url) {
  // scheme://user:password@host -> scheme://user@host
  const auto scheme = url.find("://");
  if (scheme == std::string::npos) return url;
  const auto at = url.find('@', scheme + 3);
  const auto colon = url.find(':', scheme + 3);
  if (at == std::string::npos || colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon) + url.substr(at);
}

bool is_postgres_url(const std::string& target) {
  return target.rfind("postgresql://", 0) == 0 || target.rfind("postgres://", 0) == 0;
}

std::unique_ptr<Store> open_store(const std::string& target) {
#ifdef EELAB_WITH_POSTGRES
  if (is_postgres_url(target)) return PostgresStore::open(target);
#endif
  if (is_postgres_url(target))
    throw OpenError(OpenError::Reason::unsupported, redacted_url(target),
                    "this eelab was built without PostgreSQL support");
  return std::make_unique<SqliteStore>(SqliteStore::open(target));
}

}  // namespace eelab::db

namespace eelab::db {

std::unique_ptr<JobQueue> open_job_queue(const std::string& url) {
  if (!is_postgres_url(url))
    throw OpenError(OpenError::Reason::unsupported, url,
                    "workers share a PostgreSQL store (--db postgresql://…); a SQLite file has no shared queue");
#ifdef EELAB_WITH_POSTGRES
  return PostgresStore::open(url);
#else
  throw OpenError(OpenError::Reason::unsupported, redacted_url(url), "this eelab was built without PostgreSQL support");
#endif
}

}  // namespace eelab::db
