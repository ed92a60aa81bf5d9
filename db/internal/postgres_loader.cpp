#include "db/internal/postgres_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string_view>

#include "db/errors.hpp"

namespace eelab::db::detail {

namespace {

std::string executable_dir() {
  std::string buf(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size());
  if (n <= 0 || static_cast<std::size_t>(n) >= buf.size()) return ".";
  buf.resize(static_cast<std::size_t>(n));
  const auto slash = buf.rfind('/');
  return slash == std::string::npos ? "." : buf.substr(0, slash == 0 ? 1 : slash);
}

std::mutex loader_mutex;
const PostgresModule* loaded = nullptr;  // under loader_mutex; never reset (never unloaded)

}  // namespace

std::string postgres_module_path() {
  if (const char* env = std::getenv("EELAB_POSTGRES_MODULE"); env && *env) return env;
  std::string dir = executable_dir();
  if (dir.back() != '/') dir += '/';
  return dir + kPostgresModuleFile;
}

const PostgresModule& postgres_module(const std::string& shown_target) {
  std::lock_guard lock(loader_mutex);
  if (loaded) return *loaded;
  const std::string path = postgres_module_path();
  const auto fail = [&](const std::string& what) -> OpenError {
    return OpenError(OpenError::Reason::module, shown_target,
                     "the PostgreSQL backend is the module " + path + ", which " + what);
  };
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw fail(std::string("cannot be loaded: ") + (err ? err : "unknown error") +
               " (it is built with eelab and belongs next to the executable, or at $EELAB_POSTGRES_MODULE)");
  }
  dlerror();
  void* sym = dlsym(handle, kPostgresModuleEntry);
  if (!sym) {
    const char* err = dlerror();
    const std::string reason = err ? err : kPostgresModuleEntry;  // dlclose frees dlerror's text
    dlclose(handle);
    throw fail("is not an eelab PostgreSQL module: " + reason);
  }
  const PostgresModule* module = reinterpret_cast<PostgresModuleEntry>(sym)();
  if (std::string_view(module->build) != EELAB_STORE_BUILD) {
    const std::string other = module->build;
    dlclose(handle);
    throw fail("belongs to another build (" + other + "; this eelab is " + EELAB_STORE_BUILD + ")");
  }
  loaded = module;
  return *loaded;
}

}  // namespace eelab::db::detail
