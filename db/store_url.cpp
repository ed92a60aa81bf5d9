// The URL helpers of db/open_store.hpp, in eelab_db_common: the PostgreSQL module uses them too.
#include "db/open_store.hpp"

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

}  // namespace eelab::db
