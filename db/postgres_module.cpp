// The entry point of eelab-postgres.so (db/internal/postgres_module.hpp): the only symbol the
// module exports (it is built with hidden visibility).
#include <memory>

#include "db/internal/postgres_module.hpp"
#include "db/postgres_store.hpp"

namespace {

eelab::db::PostgresStore* open_postgres(const std::string& url) {
  return eelab::db::PostgresStore::open(url).release();
}

const eelab::db::detail::PostgresModule kModule{EELAB_STORE_BUILD, &open_postgres};

}  // namespace

extern "C" __attribute__((visibility("default"))) const eelab::db::detail::PostgresModule* eelab_postgres_module() {
  return &kModule;
}
