#pragma once
// Finding and loading the PostgreSQL module (db/internal/postgres_module.hpp). Its path is
// $EELAB_POSTGRES_MODULE when that is set (the tests, whose programs live elsewhere), else
// eelab-postgres.so in the directory of the running executable (/proc/self/exe): the build tree's
// build/, or wherever the binary was installed with its module. It is loaded once (RTLD_NOW:
// every symbol now, not a crash later) and never unloaded: the stores it opens live in its code.

#include <string>

#include "db/internal/postgres_module.hpp"

namespace eelab::db::detail {

// The path the module is looked for at.
std::string postgres_module_path();
// The loaded module. Throws OpenError(Reason::module, shown_target, …) naming the module's path
// and dlerror() when it is missing or cannot be loaded (one of its libraries is missing), or when
// it belongs to another build. A failure is not remembered: the next call tries again.
const PostgresModule& postgres_module(const std::string& shown_target);

}  // namespace eelab::db::detail
